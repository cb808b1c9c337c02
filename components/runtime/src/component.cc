#include "devre/runtime/component.h"

#include <spdlog/spdlog.h>

namespace devre {

const char* to_string(SourceMode mode) {
  switch (mode) {
    case SourceMode::kOff: return "off";
    case SourceMode::kReal: return "real";
    case SourceMode::kVirtual: return "virtual";
  }
  return "?";
}

const char* to_string(Role role) {
  switch (role) {
    case Role::kControl: return "control";
    case Role::kModel: return "model";
    case Role::kSensor: return "sensor";
    case Role::kActuator: return "actuator";
  }
  return "?";
}

WriterIdentity Context::identity() const {
  const bool real = config_.role == Role::kControl ||
                    ((config_.role == Role::kSensor || config_.role == Role::kActuator) &&
                     config_.source == SourceMode::kReal);
  return WriterIdentity{real ? common::SOURCE_REAL : common::SOURCE_VIRTUAL, config_.name};
}

void HealthBook::reject(const std::string& what) {
  rejected_.fetch_add(1);
  std::lock_guard<std::mutex> lock(mutex_);
  last_error_ = what;
}

void HealthBook::error(const std::string& what) {
  errors_.fetch_add(1);
  std::lock_guard<std::mutex> lock(mutex_);
  last_error_ = what;
}

void HealthBook::set_fault(bool fault, const std::string& why) {
  fault_.store(fault);
  if (fault) {
    std::lock_guard<std::mutex> lock(mutex_);
    last_error_ = why;
  }
}

std::string HealthBook::last_error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_error_;
}

void Context::reject(const std::string& topic, const std::string& field, const std::string& why) {
  const std::string what = "rejected sample on " + topic + ": " + field + ": " + why;
  const bool first = health_.rejected() == 0;
  health_.reject(what);
  if (first || health_.rejected() % 100 == 0) {
    spdlog::warn("{}: {} ({} rejected so far)", config_.name, what, health_.rejected());
  }
}

void Context::error(const std::string& what) {
  health_.error(what);
  spdlog::error("{}: {}", config_.name, what);
}

void ComponentRegistry::add(std::string kind, Role role, std::string summary, Factory make) {
  std::string key = kind;
  entries_.emplace(std::move(key), Entry{std::move(kind), role, std::move(summary), std::move(make)});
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

}  // namespace devre
