#pragma once
// Regular expressions (ECMAScript, as std::regex): the names a user chooses with one (--topics,
// --exclude, a console's `publish` and `topics`) and the few texts the code takes apart. The one
// place std::regex is compiled (src/pattern.cc): each translation unit that used it directly
// compiled 90 KB of its templates, 3 s of a build.

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace devre {

// A text that is not a regular expression; what() says which and why.
class PatternError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class Pattern {
 public:
  // Throws PatternError: "<what> '<expression>' is not a regular expression: <why>" (without
  // `what`, from the quoted expression on).
  explicit Pattern(const std::string& expression, std::string_view what = {});

  const std::string& expression() const;
  // The whole of `text` matches.
  bool matches(std::string_view text) const;
  // When the whole of `text` matches, its groups (0: the whole text); else nullopt.
  std::optional<std::vector<std::string>> match(std::string_view text) const;
  // Group `group` of every match in `text`, in order (0: the whole match).
  std::vector<std::string> find_all(std::string_view text, std::size_t group = 0) const;
  // `text` with every match replaced by `with`, taken literally.
  std::string replace_all(std::string_view text, std::string_view with) const;

 private:
  struct Compiled;
  std::shared_ptr<const Compiled> compiled_;  // shared by copies: matching does not change it
};

}  // namespace devre
