#pragma once
// Text helpers, in devre_config's headers (no DDS).
//
// One line of figures for a message ("depth 12.30 m below the limit 10.00 m"), printf style: the
// format is a literal at every call, checked by the compiler through the attribute. At most 159
// characters (a reason, an event's text), cut beyond.

#include <cstdarg>
#include <cstdio>
#include <string>

namespace devre {

__attribute__((format(printf, 1, 2))) inline std::string line_format(const char* format, ...) {
  char line[160];
  va_list args;
  va_start(args, format);
  std::vsnprintf(line, sizeof line, format, args);
  va_end(args);
  return line;
}

// `s` as XML character data or an attribute value: & < > " ' escaped.
inline std::string xml_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace devre
