#include "devre/runtime/component.h"

#include "devre/runtime/scenario.h"

#include "devre/runtime/log.h"

namespace devre {

WriterIdentity Context::identity() const {
  // Control software derives what it writes from its inputs: it starts as REAL and follows
  // what it reads (derived_source) once it has read something.
  const bool real = config_.role == Role::kControl ||
                    ((config_.role == Role::kSensor || config_.role == Role::kActuator) &&
                     config_.source == SourceMode::kReal);
  return WriterIdentity{real ? common::SOURCE_REAL : common::SOURCE_VIRTUAL, config_.name};
}

common::Source derived_source(std::initializer_list<common::Source> inputs) {
  // Anything replayed makes the result a replay; else anything virtual makes it virtual.
  bool virt = false;
  for (const auto s : inputs) {
    if (s == common::SOURCE_REPLAY) return common::SOURCE_REPLAY;
    virt = virt || s == common::SOURCE_VIRTUAL;
  }
  return virt ? common::SOURCE_VIRTUAL : common::SOURCE_REAL;
}

std::uint64_t HealthBook::reject(const std::string& topic, const std::string& reason) {
  rejected_.fetch_add(1);
  std::lock_guard<std::mutex> lock(mutex_);
  last_reject_ = topic + ": " + reason;
  return ++rejects_[{topic, reason}];
}

void HealthBook::set_link(const system::DeviceLink& link) {
  std::lock_guard<std::mutex> lock(mutex_);
  links_[link.port()] = link;
}

std::vector<system::DeviceLink> HealthBook::links() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<system::DeviceLink> out;
  for (const auto& [port, link] : links_) out.push_back(link);
  return out;
}

std::uint64_t HealthBook::error(const std::string& what) {
  const auto n = errors_.fetch_add(1) + 1;
  std::lock_guard<std::mutex> lock(mutex_);
  last_error_ = what;
  return n;
}

void HealthBook::set_fault(bool fault, const std::string& why) {
  if (failed_.load()) return;  // a latched failure is not cleared by a passing condition
  fault_.store(fault);
  if (fault) {
    std::lock_guard<std::mutex> lock(mutex_);
    last_error_ = why;
  }
}

void HealthBook::fail(const std::string& why) {
  failed_.store(true);
  fault_.store(true);
  std::lock_guard<std::mutex> lock(mutex_);
  last_error_ = why;
}

std::string HealthBook::last_error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_error_;
}

std::string HealthBook::last_reject() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_reject_;
}

std::map<std::pair<std::string, std::string>, std::uint64_t> HealthBook::rejects() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return rejects_;
}

namespace {
// 1, 10, 100, ...: repeated messages are logged at a falling rate, each with its count.
bool worth_logging(std::uint64_t n) {
  while (n >= 10 && n % 10 == 0) n /= 10;
  return n == 1;
}
}  // namespace

void Context::reject(const std::string& topic, const std::string& field, const std::string& why) {
  const std::string reason = field + ": " + why;
  const auto n = health_.reject(topic, reason);
  if (worth_logging(n)) {
    spdlog::warn("{}: rejected sample on {}: {} ({} so far for this reason)", config_.name, topic, reason, n);
  }
}

void Context::error(const std::string& what) {
  const auto n = health_.error(what);
  if (worth_logging(n)) spdlog::error("{}: {} ({} errors so far)", config_.name, what, n);
}

void ComponentRegistry::add(std::string kind, Role role, std::string summary, Ports ports, Factory make) {
  std::string key = kind;
  entries_.emplace(std::move(key), Entry{{std::move(kind), role, std::move(summary), std::move(ports)}, std::move(make)});
}

Ports ComponentRegistry::ports_of(const ComponentConfig& config) const {
  if (config.source != SourceMode::kReplay) {
    const Entry* entry = find(config.kind);
    return entry != nullptr ? entry->ports : Ports{};
  }
  // A device played from a recording writes what the device would, read as the replay reads.
  Ports ports;
  if (const Entry* device = find(config.kind)) ports.writes = device->ports.writes;
  if (const Entry* replay = find("replay")) ports.reads = replay->ports.reads;
  return ports;
}

const ComponentRegistry::Entry* ComponentRegistry::find(const std::string& kind) const {
  auto it = entries_.find(kind);
  return it == entries_.end() ? nullptr : &it->second;
}

std::vector<std::string> ComponentRegistry::kinds(Role role) const {
  std::vector<std::string> out;
  for (const auto& [k, e] : entries_) {
    if (e.role == role) out.push_back(k);
  }
  return out;
}

std::vector<std::pair<const ComponentConfig*, std::unique_ptr<Component>>> instantiate(
    const Scenario& scenario, const ComponentRegistry& registry, const std::vector<std::string>& names) {
  std::vector<std::pair<const ComponentConfig*, std::unique_ptr<Component>>> out;
  std::vector<const ComponentConfig*> chosen;
  if (names.empty()) {
    for (const auto& i : scenario.instances()) chosen.push_back(&i);
  } else {
    for (const auto& n : names) {
      const ComponentConfig* c = scenario.instance(n);
      if (c == nullptr) {
        std::vector<std::string> all;
        for (const auto& i : scenario.instances()) all.push_back(i.name);
        throw ConfigError(scenario.file().string(), 1, 1, "components." + n,
                          "no such component in the scenario (allowed: " + join(all) + ")");
      }
      chosen.push_back(c);
    }
  }
  for (const ComponentConfig* c : chosen) {
    // A device whose source is a recording is hosted by the replay component, whatever its kind.
    const auto* entry = registry.find(c->source == SourceMode::kReplay ? std::string("replay") : c->kind);
    if (entry == nullptr) c->section.fail("source", "no replay component is registered");
    auto component = entry->make();
    component->declare_ports(registry.ports_of(*c));
    try {
      component->configure(*c);
    } catch (const ConfigError&) {
      throw;
    } catch (const std::exception& e) {
      // Not a bad key but a failure of the component's own: still one line naming the section.
      c->section.fail("", std::string("configure failed: ") + e.what());
    }
    if (c->step.data() && component->driving_inputs().empty()) {
      c->section.fail("step", "a " + c->kind + " has no driving inputs to step on (step: data is for navigation, "
                              "lowlevel and thrusters; allowed here: period)");
    }
    out.emplace_back(c, std::move(component));
  }
  return out;
}

}  // namespace devre
