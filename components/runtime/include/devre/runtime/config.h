#pragma once
// Configuration nodes: a YAML node that knows the file, line, column and key path it came from,
// so that every configuration error is one line
//
//   FILE:LINE:COL: KEY: what is wrong (allowed: ...)
//
// Components read and validate their own section through this interface (there is no central
// parser that knows every component). Unknown keys are errors; numbers must be finite and in
// range; file references resolve relative to the file that names them.

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace devre {

// A configuration error. what() is the one-line message described above.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, int line, int column, std::string key, std::string problem);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string key_;
};

// An inclusive numeric range; an empty bound is open.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;

  static Range at_least(double v) { return {v, std::numeric_limits<double>::infinity(), false}; }
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true}; }
  static Range between(double lo, double hi) { return {lo, hi, false}; }
  bool contains(double v) const;
  std::string describe() const;
};

class ConfigNode {
 public:
  ConfigNode() = default;

  // Parses a YAML file. Throws ConfigError for a missing file or a syntax error.
  static ConfigNode load_file(const std::filesystem::path& path);
  // Parses YAML text that stands for `path` (for tests and embedded defaults).
  static ConfigNode load_string(const std::string& text, const std::filesystem::path& path);

  // The node's own position and key path ("components.dynamics.rate_hz").
  const std::string& path() const { return key_path_; }
  const std::filesystem::path& file() const { return *file_; }
  int line() const;
  int column() const;
  bool defined() const { return node_.IsDefined() && !node_.IsNull(); }
  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  bool is_scalar() const { return node_.IsScalar(); }
  const YAML::Node& yaml() const { return node_; }

  // Throws ConfigError at this node's position, naming `key` below this node ("" = this node).
  [[noreturn]] void fail(std::string_view key, const std::string& problem) const;

  // Children. find() gives nullopt for an absent or null key; child() fails for it.
  bool has(std::string_view key) const;
  std::optional<ConfigNode> find(std::string_view key) const;
  ConfigNode child(std::string_view key) const;
  // Map entries in file order; fails if this node is not a map or a key repeats.
  std::vector<std::pair<std::string, ConfigNode>> entries() const;
  // Sequence items; fails if this node is not a sequence.
  std::vector<ConfigNode> items() const;

  // Fails at the first key that is not one of `allowed` (nor reserved, see reserve()).
  void allow_keys(std::initializer_list<std::string_view> allowed) const;
  void allow_keys(const std::vector<std::string>& allowed) const;
  // Keys that a section may always carry because its owner consumes them (e.g. "kind").
  ConfigNode reserve(std::vector<std::string> keys) const;

  // Typed scalars. The *_or forms give `fallback` for an absent key.
  double number(std::string_view key, Range range = {}) const;
  double number_or(std::string_view key, double fallback, Range range = {}) const;
  long long integer(std::string_view key, Range range = {}) const;
  long long integer_or(std::string_view key, long long fallback, Range range = {}) const;
  bool boolean(std::string_view key) const;
  bool boolean_or(std::string_view key, bool fallback) const;
  std::string string(std::string_view key) const;
  std::string string_or(std::string_view key, const std::string& fallback) const;
  // A string that must be one of `allowed`.
  std::string choice(std::string_view key, std::initializer_list<std::string_view> allowed) const;
  std::string choice_or(std::string_view key, std::string_view fallback,
                        std::initializer_list<std::string_view> allowed) const;
  // The entry of `table` (a map keyed by name) that the string at `key` names; for another name
  // an error at the key: "unknown <what> 'name' (allowed: the table's names)".
  template <class Map>
  typename Map::const_iterator entry(std::string_view key, const Map& table, std::string_view what) const {
    const std::string name = string(key);
    const auto it = table.find(name);
    if (it == table.end()) {
      std::vector<std::string> names;
      for (const auto& kv : table) names.push_back(kv.first);
      fail_unknown(key, what, name, names);
    }
    return it;
  }
  [[noreturn]] void fail_unknown(std::string_view key, std::string_view what, const std::string& name,
                                 const std::vector<std::string>& allowed) const;
  // A list of numbers of the given size (0 = any size).
  std::vector<double> numbers(std::string_view key, std::size_t size = 0, Range range = {}) const;
  std::vector<std::string> strings(std::string_view key) const;
  // This node itself as a scalar.
  double as_number(Range range = {}) const;
  std::string as_string() const;

  // A file named by `key`, resolved relative to this node's file; fails if it does not exist.
  std::filesystem::path file_path(std::string_view key) const;
  // Loads the YAML file named by `key` (resolved as above).
  ConfigNode include(std::string_view key) const;

 private:
  ConfigNode(YAML::Node node, std::shared_ptr<const std::filesystem::path> file,
             std::string key_path, std::shared_ptr<const std::vector<std::string>> reserved);
  ConfigNode at(std::string_view key, const YAML::Node& value) const;
  // The position errors about this node itself point at: its key for a map or list (whose
  // value starts on a later line), else the value.
  YAML::Mark own_mark() const;
  std::string child_path(std::string_view key) const;
  [[noreturn]] void fail_at(const YAML::Mark& mark, const std::string& key,
                            const std::string& problem) const;
  YAML::Mark mark_of(std::string_view key) const;

  YAML::Node node_;
  YAML::Mark key_mark_ = YAML::Mark::null_mark();  // where this node's key is, if it has one
  std::shared_ptr<const std::filesystem::path> file_;
  std::string key_path_;
  std::shared_ptr<const std::vector<std::string>> reserved_;
};

// A number as messages show it (the stream's default: 0.3, 200, 1e+06).
std::string format_number(double v);

// "a, b, c" from a list of names.
std::string join(const std::vector<std::string>& names, std::string_view separator = ", ");

}  // namespace devre
