#include "devre/runtime/overrides.h"

#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace devre {
namespace {

std::vector<std::string> split_path(const std::string& key_path) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(key_path);
  while (std::getline(in, part, '.')) parts.push_back(part);
  return parts;
}

bool is_index(const std::string& s) {
  return !s.empty() && s.size() < 9 && s.find_first_not_of("0123456789") == std::string::npos;
}

// The child of `node` at `part`, or an undefined node.
YAML::Node child(const YAML::Node& node, const std::string& part) {
  if (node.IsSequence()) {
    if (!is_index(part)) return YAML::Node(YAML::NodeType::Undefined);
    const std::size_t i = std::stoul(part);
    return i < node.size() ? node[i] : YAML::Node(YAML::NodeType::Undefined);
  }
  if (node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (it->first.as<std::string>() == part) return it->second;
    }
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

}  // namespace

std::string exact_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  // The shortest form that reads back the same, where there is one.
  for (int digits = 6; digits < 17; ++digits) {
    char shorter[32];
    std::snprintf(shorter, sizeof shorter, "%.*g", digits, v);
    if (std::strtod(shorter, nullptr) == v) return shorter;
  }
  return buf;
}

bool has_key_path(const ConfigNode& root, const std::string& key_path) {
  YAML::Node node = root.yaml();
  for (const std::string& part : split_path(key_path)) {
    node.reset(child(node, part));  // reset, not =: assigning a node writes into the tree
    if (!node.IsDefined()) return false;
  }
  return true;
}

Overrides Overrides::load_file(const std::filesystem::path& path) {
  const ConfigNode root = ConfigNode::load_file(path);
  if (!root.defined()) return {};
  if (!root.is_map()) root.fail("", "an overrides file is a map of set: and faults:");
  root.allow_keys({"set", "faults"});
  Overrides o;
  if (auto set = root.find("set")) {
    for (const auto& [key, value] : set->entries()) o.set.emplace_back(key, YAML::Clone(value.yaml()));
  }
  if (auto faults = root.find("faults")) {
    for (const auto& f : faults->items()) {
      if (!f.is_map()) f.fail("", "a fault is a map (device, kind, at_s, ...)");
      o.faults.push_back(YAML::Clone(f.yaml()));
    }
  }
  return o;
}

std::string Overrides::to_yaml(const std::string& comment) const {
  YAML::Emitter out;
  out << YAML::BeginMap;
  if (!set.empty()) {
    out << YAML::Key << "set" << YAML::Value << YAML::BeginMap;
    for (const auto& [key, value] : set) out << YAML::Key << key << YAML::Value << YAML::Flow << value;
    out << YAML::EndMap;
  }
  if (!faults.empty()) {
    out << YAML::Key << "faults" << YAML::Value << YAML::BeginSeq;
    for (const auto& f : faults) out << YAML::Flow << f;
    out << YAML::EndSeq;
  }
  out << YAML::EndMap;
  std::string text;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) text += "# " + line + "\n";
  return text + (empty() ? std::string("{}") : std::string(out.c_str())) + "\n";
}

void Overrides::apply(const ConfigNode& root) const {
  for (const auto& [key_path, value] : set) {
    const auto parts = split_path(key_path);
    YAML::Node node = root.yaml();
    std::string prefix;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      prefix += (i == 0 ? "" : ".") + parts[i];
      node.reset(child(node, parts[i]));  // reset, not =: assigning a node writes into the tree
      if (!node.IsDefined() || !(node.IsMap() || node.IsSequence())) {
        root.fail(key_path, "the scenario has no " + prefix + " to set this key in");
      }
    }
    const std::string& last = parts.empty() ? key_path : parts.back();
    YAML::Node target = child(node, last);
    if (target.IsDefined() && target.IsScalar() && value.IsScalar()) {
      target = value.Scalar();  // in place: the scenario's line stays the key's
    } else if (node.IsMap()) {
      node[last] = value;
    } else if (target.IsDefined()) {
      target = value;
    } else {
      root.fail(key_path, "the scenario's list has no item " + last);
    }
  }
  if (!faults.empty()) {
    YAML::Node r = root.yaml();
    YAML::Node list = child(r, "faults");
    if (!list.IsDefined() || list.IsNull()) {
      r["faults"] = YAML::Node(YAML::NodeType::Sequence);
      list.reset(r["faults"]);
    }
    if (!list.IsSequence()) root.fail("faults", "a list of faults");
    for (const auto& f : faults) list.push_back(f);
  }
}

}  // namespace devre
