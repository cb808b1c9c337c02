#include "devre/runtime/embedded.h"

#include <stdexcept>
#include <string>

namespace devre {

std::string_view embedded_file(std::string_view name) {
  for (const auto& f : embedded::files()) {
    if (f.name == name) return f.text;
  }
  throw std::out_of_range("no embedded file named " + std::string(name));
}

}  // namespace devre
