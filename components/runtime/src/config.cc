#include "devre/runtime/config.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace devre {
namespace {

std::string format_error(const std::string& file, int line, int column, const std::string& key,
                         const std::string& problem) {
  std::ostringstream out;
  out << file << ':' << line << ':' << column << ": " << (key.empty() ? "(document)" : key)
      << ": " << problem;
  return out.str();
}

}  // namespace

std::string format_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

ConfigError::ConfigError(std::string file, int line, int column, std::string key,
                         std::string problem)
    : std::runtime_error(format_error(file, line, column, key, problem)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      key_(std::move(key)) {}

bool Range::contains(double v) const {
  if (min_exclusive ? !(v > min) : !(v >= min)) return false;
  return v <= max;
}

std::string Range::describe() const {
  const bool lo = std::isfinite(min);
  const bool hi = std::isfinite(max);
  if (lo && hi) return (min_exclusive ? "(" : "[") + format_number(min) + ", " + format_number(max) + "]";
  if (lo) return (min_exclusive ? "> " : ">= ") + format_number(min);
  if (hi) return "<= " + format_number(max);
  return "any finite number";
}

std::string join(const std::vector<std::string>& names, std::string_view separator) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += separator;
    out += n;
  }
  return out;
}

ConfigNode::ConfigNode(YAML::Node node, std::shared_ptr<const std::filesystem::path> file,
                       std::string key_path,
                       std::shared_ptr<const std::vector<std::string>> reserved)
    : node_(std::move(node)),
      file_(std::move(file)),
      key_path_(std::move(key_path)),
      reserved_(std::move(reserved)) {}

ConfigNode ConfigNode::load_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) {
    throw ConfigError(path.string(), 1, 1, "(file)", "cannot open file");
  }
  std::stringstream text;
  text << in.rdbuf();
  return load_string(text.str(), path);
}

ConfigNode ConfigNode::load_string(const std::string& text, const std::filesystem::path& path) {
  auto file = std::make_shared<const std::filesystem::path>(path);
  try {
    YAML::Node root = YAML::Load(text);
    if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    return ConfigNode(root, file, "", nullptr);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path.string(), e.mark.line + 1, e.mark.column + 1, "yaml",
                      "syntax error: " + e.msg);
  }
}

int ConfigNode::line() const { return own_mark().is_null() ? 1 : own_mark().line + 1; }
int ConfigNode::column() const { return own_mark().is_null() ? 1 : own_mark().column + 1; }

std::string ConfigNode::child_path(std::string_view key) const {
  if (key.empty()) return key_path_;
  if (key_path_.empty()) return std::string(key);
  return key_path_ + "." + std::string(key);
}

void ConfigNode::fail_at(const YAML::Mark& mark, const std::string& key,
                         const std::string& problem) const {
  const int line = mark.is_null() ? 1 : mark.line + 1;
  const int column = mark.is_null() ? 1 : mark.column + 1;
  throw ConfigError(file_ ? file_->string() : "(unknown)", line, column, key, problem);
}

YAML::Mark ConfigNode::mark_of(std::string_view key) const {
  // The key's own position: for a block map value the value starts on the next line.
  if (!key.empty() && node_.IsMap()) {
    for (const auto& kv : node_) {
      if (kv.first.IsScalar() && kv.first.Scalar() == key && !kv.first.Mark().is_null()) return kv.first.Mark();
    }
  }
  return own_mark();  // an absent key: where the map that lacks it is named
}

void ConfigNode::fail(std::string_view key, const std::string& problem) const {
  fail_at(key.empty() ? own_mark() : mark_of(key), child_path(key), problem);
}

bool ConfigNode::has(std::string_view key) const {
  if (!node_.IsMap()) return false;
  const YAML::Node value = node_[std::string(key)];
  return value.IsDefined() && !value.IsNull();
}

ConfigNode ConfigNode::at(std::string_view key, const YAML::Node& value) const {
  ConfigNode c(value, file_, child_path(key), nullptr);
  c.key_mark_ = mark_of(key);
  return c;
}

YAML::Mark ConfigNode::own_mark() const {
  if (!key_mark_.is_null() && !node_.IsScalar()) return key_mark_;
  return node_.Mark();
}

std::optional<ConfigNode> ConfigNode::find(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  return at(key, node_[std::string(key)]);
}

ConfigNode ConfigNode::child(std::string_view key) const {
  if (!node_.IsMap()) fail("", "expected a map with key '" + std::string(key) + "'");
  if (!has(key)) fail_at(own_mark(), child_path(key), "missing required key");
  return at(key, node_[std::string(key)]);
}

std::vector<std::pair<std::string, ConfigNode>> ConfigNode::entries() const {
  if (!node_.IsMap()) fail("", "expected a map");
  std::vector<std::pair<std::string, ConfigNode>> out;
  std::set<std::string> seen;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (!seen.insert(key).second) fail_at(kv.first.Mark(), child_path(key), "duplicate key");
    ConfigNode c(kv.second, file_, child_path(key), nullptr);
    c.key_mark_ = kv.first.Mark();
    out.emplace_back(key, std::move(c));
  }
  return out;
}

std::vector<ConfigNode> ConfigNode::items() const {
  if (!node_.IsSequence()) fail("", "expected a list");
  std::vector<ConfigNode> out;
  std::size_t i = 0;
  for (const auto& item : node_) {
    out.push_back(ConfigNode(item, file_, key_path_ + "[" + std::to_string(i++) + "]", nullptr));
  }
  return out;
}

void ConfigNode::allow_keys(std::initializer_list<std::string_view> allowed) const {
  std::vector<std::string> list;
  for (auto a : allowed) list.emplace_back(a);
  allow_keys(list);
}

void ConfigNode::allow_keys(const std::vector<std::string>& allowed) const {
  if (!defined()) return;
  if (!node_.IsMap()) fail("", "expected a map (allowed keys: " + join(allowed) + ")");
  std::vector<std::string> all = allowed;
  if (reserved_) all.insert(all.end(), reserved_->begin(), reserved_->end());
  std::set<std::string> seen;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (!seen.insert(key).second) fail_at(kv.first.Mark(), child_path(key), "duplicate key");
    bool known = false;
    for (const auto& a : all) known = known || a == key;
    if (!known) fail_at(kv.first.Mark(), child_path(key), "unknown key (allowed: " + join(all) + ")");
  }
}

ConfigNode ConfigNode::reserve(std::vector<std::string> keys) const {
  ConfigNode copy = *this;
  if (reserved_) keys.insert(keys.end(), reserved_->begin(), reserved_->end());
  copy.reserved_ = std::make_shared<const std::vector<std::string>>(std::move(keys));
  return copy;
}

double ConfigNode::as_number(Range range) const {
  if (!node_.IsScalar()) fail("", "expected a number, got a " + std::string(node_.IsMap() ? "map" : "list"));
  double v = 0.0;
  try {
    v = node_.as<double>();
  } catch (const YAML::Exception&) {
    fail("", "expected a number, got '" + node_.Scalar() + "'");
  }
  if (!std::isfinite(v)) fail("", "must be a finite number, got '" + node_.Scalar() + "'");
  if (!range.contains(v)) fail("", "out of range: " + node_.Scalar() + " (allowed: " + range.describe() + ")");
  return v;
}

std::string ConfigNode::as_string() const {
  if (!node_.IsScalar()) fail("", "expected a string");
  return node_.Scalar();
}

double ConfigNode::number(std::string_view key, Range range) const {
  return child(key).as_number(range);
}

double ConfigNode::number_or(std::string_view key, double fallback, Range range) const {
  return has(key) ? number(key, range) : fallback;
}

long long ConfigNode::integer(std::string_view key, Range range) const {
  const ConfigNode c = child(key);
  const double v = c.as_number(range);
  if (std::floor(v) != v || std::abs(v) > 9.0e15) c.fail("", "expected an integer, got '" + c.node_.Scalar() + "'");
  return static_cast<long long>(v);
}

long long ConfigNode::integer_or(std::string_view key, long long fallback, Range range) const {
  return has(key) ? integer(key, range) : fallback;
}

bool ConfigNode::boolean(std::string_view key) const {
  const ConfigNode c = child(key);
  bool v = false;
  if (!c.node_.IsScalar() || !YAML::convert<bool>::decode(c.node_, v)) {
    c.fail("", "expected true or false, got '" + (c.node_.IsScalar() ? c.node_.Scalar() : std::string("a collection")) + "'");
  }
  return v;
}

bool ConfigNode::boolean_or(std::string_view key, bool fallback) const {
  return has(key) ? boolean(key) : fallback;
}

std::string ConfigNode::string(std::string_view key) const {
  const ConfigNode c = child(key);
  if (!c.node_.IsScalar()) c.fail("", "expected a string");
  return c.node_.Scalar();
}

std::string ConfigNode::string_or(std::string_view key, const std::string& fallback) const {
  return has(key) ? string(key) : fallback;
}

std::string ConfigNode::choice(std::string_view key,
                               std::initializer_list<std::string_view> allowed) const {
  const std::string v = string(key);
  std::vector<std::string> names;
  for (auto a : allowed) {
    if (a == v) return v;
    names.emplace_back(a);
  }
  fail(key, "'" + v + "' is not allowed (allowed: " + join(names) + ")");
}

void ConfigNode::fail_unknown(std::string_view key, std::string_view what, const std::string& name,
                              const std::vector<std::string>& allowed) const {
  fail(key, "unknown " + std::string(what) + " '" + name + "' (allowed: " + join(allowed) + ")");
}

std::string ConfigNode::choice_or(std::string_view key, std::string_view fallback,
                                  std::initializer_list<std::string_view> allowed) const {
  return has(key) ? choice(key, allowed) : std::string(fallback);
}

std::vector<double> ConfigNode::numbers(std::string_view key, std::size_t size, Range range) const {
  const ConfigNode c = child(key);
  if (!c.is_sequence()) c.fail("", "expected a list of numbers");
  std::vector<double> out;
  for (const auto& item : c.items()) out.push_back(item.as_number(range));
  if (size != 0 && out.size() != size) {
    c.fail("", "expected " + std::to_string(size) + " numbers, got " + std::to_string(out.size()));
  }
  return out;
}

std::vector<std::string> ConfigNode::strings(std::string_view key) const {
  const ConfigNode c = child(key);
  if (!c.is_sequence()) c.fail("", "expected a list of strings");
  std::vector<std::string> out;
  for (const auto& item : c.items()) out.push_back(item.as_string());
  return out;
}

std::filesystem::path ConfigNode::file_path(std::string_view key) const {
  const std::string name = string(key);
  std::filesystem::path p(name);
  if (p.is_relative()) p = file_->parent_path() / p;
  if (!std::filesystem::is_regular_file(p)) fail(key, "file not found: " + p.lexically_normal().string());
  return p.lexically_normal();
}

ConfigNode ConfigNode::include(std::string_view key) const { return load_file(file_path(key)); }

}  // namespace devre
