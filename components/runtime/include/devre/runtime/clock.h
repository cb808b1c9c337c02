#pragma once
// Time as components see it: the scenario clock. No component reads a system clock: it asks the
// Clock it is given (Context::now_ns), so that tests drive time and lockstep runs replace the
// wall clock. Every clock is monotonic: timeouts, staleness and dt computed from it survive an
// NTP step of the system clock.

#include <atomic>
#include <cstdint>

#include "devre/units.h"

namespace devre {

class Clock {
 public:
  virtual ~Clock() = default;
  // Scenario time now [ns]: the stamp of samples produced now (epoch_ns() + time since start).
  virtual std::int64_t now_ns() const = 0;
  // Wall-clock time (Unix epoch) at which the scenario started [ns]; 0 in lockstep, so that
  // stamps do not depend on when a run was started.
  virtual std::int64_t epoch_ns() const = 0;
  // Scenario seconds per wall second (1 real time; 0 lockstep as fast as possible).
  virtual double rate() const = 0;
  virtual bool lockstep() const = 0;
};

// Real time: stamps are Unix-epoch nanoseconds, so that the samples of the machines of a lab
// line up, but they advance with the monotonic clock from the moment of construction: a step of
// the system clock while running changes no stamp and trips no timeout.
class RealTimeClock final : public Clock {
 public:
  RealTimeClock();
  std::int64_t now_ns() const override;
  std::int64_t epoch_ns() const override { return epoch_ns_; }
  double rate() const override { return 1.0; }
  bool lockstep() const override { return false; }

 private:
  std::int64_t epoch_ns_;   // system clock at construction
  std::int64_t steady0_ns_; // monotonic clock at construction
};

// Lockstep: the time of the tick being stepped, set by the host between ticks. Scenario time
// starts at 0 (epoch 0), so the same scenario gives the same stamps on every run.
class LockstepClock final : public Clock {
 public:
  explicit LockstepClock(double speed = 0.0) : speed_(speed) {}
  std::int64_t now_ns() const override { return now_ns_.load(std::memory_order_acquire); }
  std::int64_t epoch_ns() const override { return 0; }
  double rate() const override { return speed_; }
  bool lockstep() const override { return true; }
  void set_ns(std::int64_t t_ns) { now_ns_.store(t_ns, std::memory_order_release); }

 private:
  double speed_;
  std::atomic<std::int64_t> now_ns_{0};
};

// A clock that moves only when told to (tests).
class ManualClock final : public Clock {
 public:
  explicit ManualClock(std::int64_t start_ns = 0) : now_ns_(start_ns), epoch_ns_(start_ns) {}
  std::int64_t now_ns() const override { return now_ns_; }
  std::int64_t epoch_ns() const override { return epoch_ns_; }
  double rate() const override { return 0.0; }
  bool lockstep() const override { return true; }
  void advance_ns(std::int64_t dt_ns) { now_ns_ += dt_ns; }
  void set_ns(std::int64_t t_ns) { now_ns_ = t_ns; }

 private:
  std::int64_t now_ns_;
  std::int64_t epoch_ns_;
};

// ns_to_s, s_to_ns: devre/units.h.

}  // namespace devre
