#pragma once
// Hosts components in one process: each gets its own DDS participant and its own thread, runs
// configure -> activate -> step at its rate -> deactivate -> shutdown, and sends a heartbeat on
// system/health once a second and at every state change. An exception from step() is counted
// and reported; it never stops the component.

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "devre/runtime/component.h"
#include "devre/runtime/scenario.h"

namespace devre {

struct HostOptions {
  int domain_id = 0;
  Network network = Network::kLocal;
  double heartbeat_period_s = 1.0;
};

class ComponentHost {
 public:
  using Instances = std::vector<std::pair<const ComponentConfig*, std::unique_ptr<Component>>>;

  ComponentHost(Instances instances, HostOptions options);
  ~ComponentHost();

  // Starts every component's thread and returns once each has activated (or failed to).
  void start();
  // Asks every component to stop; returns at once.
  void request_stop();
  // Waits for every component to finish shutting down.
  void join();
  // True if a component failed to activate.
  bool failed() const { return failed_.load(); }
  std::size_t size() const { return slots_.size(); }

 private:
  struct Slot;
  void run(Slot& slot);

  HostOptions options_;
  std::vector<std::unique_ptr<Slot>> slots_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> failed_{false};
};

// SIGINT and SIGTERM as a stop request. install() blocks both signals in the calling thread and
// in every thread created after it, so it must run before any participant exists; wait_for()
// then receives them synchronously.
class StopSignal {
 public:
  static void install();
  // Returns the signal number if one arrived within `timeout`, else 0.
  static int wait_for(std::chrono::milliseconds timeout);
};

}  // namespace devre
