#pragma once
// The component model. A component is a small core (no DDS) plus this thin shell, hosted by a
// ComponentHost that gives it its own DDS participant and its own thread:
//
//   configure(section)  read and validate the component's own scenario section; no DDS.
//                       Throws ConfigError naming the file, line and key.
//   activate(ctx)       create readers and writers on ctx.bus(); start publishing.
//   step(ctx)           one iteration of the loop, at rate_hz() (or, with `step: data`, on each
//                       sample of its driving_inputs()); reads inputs with take(),
//                       rejects and counts bad samples (never throws for them), writes outputs.
//   deactivate(ctx)     stop acting (e.g. command zero thrust); entities still exist.
//   shutdown()          release readers and writers; the host then deletes the participant.

#include <atomic>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "devre/runtime/bus.h"
#include "devre/runtime/component_config.h"
#include "devre/runtime/config.h"

namespace devre {

class Context;

// The source a derived sample carries (navigation's estimate, a controller's command): REPLAY if
// any input was replayed, else VIRTUAL if any was virtual, else REAL.
common::Source derived_source(std::initializer_list<common::Source> inputs);

class Component {
 public:
  virtual ~Component() = default;
  virtual void configure(const ComponentConfig& config) = 0;
  virtual void activate(Context& ctx) = 0;
  virtual void step(Context& ctx) = 0;
  virtual void deactivate(Context& ctx) { (void)ctx; }
  virtual void shutdown() {}
  // Loop rate [Hz]; fixed after configure(), which sets rate_hz_ (or overrides this).
  virtual double rate_hz() const { return rate_hz_; }
  // The inputs that drive this component (known after configure()): the topics on whose samples
  // it steps with `step: data`, and whose samples' origin what it writes carries
  // (header.origin_ns). None: it starts chains (a sensor, a model, an operator's tool).
  virtual std::vector<std::string> driving_inputs() const { return {}; }
  // The topics it may write and read (its kind's, KindInfo::ports), given by instantiate();
  // nullptr for a component made by hand (a test's), whose bus then checks nothing.
  const Ports* ports() const { return ports_ ? &*ports_ : nullptr; }
  void declare_ports(Ports ports) { ports_ = std::move(ports); }

 protected:
  double rate_hz_ = 10.0;

 private:
  std::optional<Ports> ports_;
};

// Per-component counters, the latest error and the latest rejection, published on
// system/health.
class HealthBook {
 public:
  // A rejected input sample of `topic`; `reason` is "field: why". Returns the count so far.
  std::uint64_t reject(const std::string& topic, const std::string& reason);
  // An error in the component's own work. Returns the count so far.
  std::uint64_t error(const std::string& what);
  std::uint64_t rejected() const { return rejected_.load(); }
  std::uint64_t errors() const { return errors_.load(); }
  std::string last_error() const;
  std::string last_reject() const;
  // Rejections per (topic, reason).
  std::map<std::pair<std::string, std::string>, std::uint64_t> rejects() const;
  // Degraded (FAULT) while `fault` holds; `why` becomes last_error. Not counted as an error.
  void set_fault(bool fault, const std::string& why = "");
  bool fault() const { return fault_.load(); }
  // Latched FAULT: the component cannot go on (an exception from a hook, a diverged model).
  void fail(const std::string& why);
  bool failed() const { return failed_.load(); }
  // Scenario time skipped because the component fell behind the wall clock.
  void add_skipped_ns(std::int64_t ns) { skipped_ns_.fetch_add(ns); }
  std::int64_t skipped_ns() const { return skipped_ns_.load(); }
  // A hardware driver's line to a device (keyed by port), reported in every heartbeat.
  void set_link(const system::DeviceLink& link);
  std::vector<system::DeviceLink> links() const;

 private:
  std::atomic<std::uint64_t> rejected_{0};
  std::atomic<std::uint64_t> errors_{0};
  std::atomic<bool> fault_{false};
  std::atomic<bool> failed_{false};
  std::atomic<std::int64_t> skipped_ns_{0};
  mutable std::mutex mutex_;
  std::string last_error_;
  std::string last_reject_;
  std::map<std::pair<std::string, std::string>, std::uint64_t> rejects_;
  std::map<std::string, system::DeviceLink> links_;
};

// The component's view of the running system.
class Context {
 public:
  Context(const ComponentConfig& config, Participant& bus, HealthBook& health, Wakeup& wakeup)
      : config_(config), bus_(bus), health_(health), wakeup_(wakeup) {}
  const std::string& name() const { return config_.name; }
  const ComponentConfig& config() const { return config_; }
  Participant& bus() { return bus_; }
  const Clock& clock() const { return bus_.clock(); }
  // The header identity of what this component writes: its name, and REAL or VIRTUAL by role
  // and selected source.
  WriterIdentity identity() const;
  // Pass to Participant::reader() to run step() as soon as a sample arrives, not only at rate_hz.
  Wakeup& wakeup() { return wakeup_; }
  std::int64_t now_ns() const { return bus_.clock().now_ns(); }
  bool lockstep() const { return bus_.clock().lockstep(); }
  // A bad input sample: counted per topic and reason, reported in health, logged for the
  // first of each reason and then at every power of ten.
  void reject(const std::string& topic, const std::string& field, const std::string& why);
  // A recoverable error in the loop: counted, logged the same throttled way.
  void error(const std::string& what);
  HealthBook& health() { return health_; }

 private:
  const ComponentConfig& config_;
  Participant& bus_;
  HealthBook& health_;
  Wakeup& wakeup_;
};

// Kind name -> factory. The devre executable registers every kind it can host.
class ComponentRegistry final : public ComponentKinds {
 public:
  using Factory = std::function<std::unique_ptr<Component>()>;
  struct Entry : KindInfo {
    Factory make;
  };

  void add(std::string kind, Role role, std::string summary, Ports ports, Factory make);
  // The ports an instance gets: its kind's (a device played from a recording: its device's writes).
  Ports ports_of(const ComponentConfig& config) const;
  const Entry* find(const std::string& kind) const;
  const KindInfo* find_kind(const std::string& kind) const override { return find(kind); }
  std::vector<std::string> kinds(Role role) const override;
  const std::map<std::string, Entry>& entries() const { return entries_; }

 private:
  std::map<std::string, Entry> entries_;
};

// Creates and configures the named instances of a scenario (all if `names` is empty). Each
// component validates its own section: this is what `devre check` runs. Throws ConfigError.
std::vector<std::pair<const ComponentConfig*, std::unique_ptr<Component>>> instantiate(
    const Scenario& scenario, const ComponentRegistry& registry, const std::vector<std::string>& names = {});

}  // namespace devre
