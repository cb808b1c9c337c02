#include "devre/runtime/pattern.h"

#include <regex>

namespace devre {

struct Pattern::Compiled {
  std::string expression;
  std::regex re;
};

Pattern::Pattern(const std::string& expression, std::string_view what) {
  try {
    compiled_ = std::make_shared<const Compiled>(Compiled{expression, std::regex(expression, std::regex::ECMAScript)});
  } catch (const std::regex_error& e) {
    const std::string quoted = "'" + expression + "' is not a regular expression: " + e.what();
    throw PatternError(what.empty() ? quoted : std::string(what) + " " + quoted);
  }
}

const std::string& Pattern::expression() const { return compiled_->expression; }

bool Pattern::matches(std::string_view text) const {
  return std::regex_match(text.begin(), text.end(), compiled_->re);
}

std::optional<std::vector<std::string>> Pattern::match(std::string_view text) const {
  std::match_results<std::string_view::const_iterator> m;
  if (!std::regex_match(text.begin(), text.end(), m, compiled_->re)) return std::nullopt;
  std::vector<std::string> groups;
  groups.reserve(m.size());
  for (const auto& g : m) groups.push_back(g.str());
  return groups;
}

std::vector<std::string> Pattern::find_all(std::string_view text, std::size_t group) const {
  std::vector<std::string> found;
  using It = std::regex_iterator<std::string_view::const_iterator>;
  for (It it(text.begin(), text.end(), compiled_->re), end; it != end; ++it) {
    if (group < it->size()) found.push_back((*it)[static_cast<int>(group)].str());
  }
  return found;
}

std::string Pattern::replace_all(std::string_view text, std::string_view with) const {
  std::string out;
  auto last = text.begin();
  using It = std::regex_iterator<std::string_view::const_iterator>;
  for (It it(text.begin(), text.end(), compiled_->re), end; it != end; ++it) {
    out.append(last, (*it)[0].first);
    out.append(with);
    last = (*it)[0].second;
  }
  out.append(last, text.end());
  return out;
}

}  // namespace devre
