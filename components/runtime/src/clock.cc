#include "devre/runtime/clock.h"

#include <chrono>

namespace devre {
namespace {
std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}
std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

RealTimeClock::RealTimeClock() : epoch_ns_(wall_ns()), steady0_ns_(steady_ns()) {}
std::int64_t RealTimeClock::now_ns() const { return epoch_ns_ + (steady_ns() - steady0_ns_); }

}  // namespace devre
