#include "devre/runtime/component_config.h"

#include <fnmatch.h>

#include <algorithm>
#include <stdexcept>

namespace devre {

Network parse_network(const std::string& name) {
  if (name == "local") return Network::kLocal;
  if (name == "lab") return Network::kLab;
  throw std::invalid_argument("unknown network '" + name + "' (allowed: local, lab)");
}

namespace {

bool any_matches(const std::vector<std::string>& patterns, const std::string& topic) {
  return std::any_of(patterns.begin(), patterns.end(),
                     [&](const std::string& p) { return ::fnmatch(p.c_str(), topic.c_str(), 0) == 0; });
}

void add_missing(std::vector<std::string>& to, const std::vector<std::string>& from) {
  for (const auto& p : from) {
    if (std::find(to.begin(), to.end(), p) == to.end()) to.push_back(p);
  }
}

}  // namespace

bool Ports::allows_write(const std::string& topic) const { return any_matches(writes, topic); }
bool Ports::allows_read(const std::string& topic) const { return any_matches(reads, topic); }

Ports& Ports::merge(const Ports& other) {
  add_missing(writes, other.writes);
  add_missing(reads, other.reads);
  return *this;
}

}  // namespace devre
