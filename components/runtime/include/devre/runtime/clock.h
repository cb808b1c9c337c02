#pragma once
// Time as components see it. No component reads a system clock: it asks the Clock it is given,
// so that tests drive time and lockstep runs replace the wall clock.

#include <cstdint>

namespace devre {

class Clock {
 public:
  virtual ~Clock() = default;
  // Scenario time now [ns]: the stamp of samples produced now.
  virtual std::int64_t now_ns() const = 0;
  // Wall-clock time (Unix epoch) at which the scenario started [ns].
  virtual std::int64_t epoch_ns() const = 0;
  // Scenario seconds per wall second.
  virtual double rate() const = 0;
  virtual bool lockstep() const = 0;
};

// Real time: stamps are Unix-epoch nanoseconds of the (NTP-synchronised) system clock, so that
// samples from the machines of a lab line up.
class RealTimeClock final : public Clock {
 public:
  RealTimeClock();
  std::int64_t now_ns() const override;
  std::int64_t epoch_ns() const override { return epoch_ns_; }
  double rate() const override { return 1.0; }
  bool lockstep() const override { return false; }

 private:
  std::int64_t epoch_ns_;
};

// A clock that moves only when told to (tests, and the lockstep master's view of itself).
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

inline constexpr double kNsPerS = 1e9;
inline double ns_to_s(std::int64_t ns) { return static_cast<double>(ns) / kNsPerS; }
inline std::int64_t s_to_ns(double s) { return static_cast<std::int64_t>(s * kNsPerS); }

}  // namespace devre
