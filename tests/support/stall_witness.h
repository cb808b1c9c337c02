#pragma once
// A witness of the machine's own stalls, for tests of real-time behaviour on a shared virtual
// machine. One thread per core, pinned to it, at a SCHED_FIFO priority above everything under
// test (where the machine grants it), wakes every millisecond on an absolute deadline and notes
// how late it woke. Nothing of ours runs above it, so a late wake is the machine's: the
// hypervisor took the core, or the kernel did. A test then judges the path it measures where the
// witness saw the machine give the cores, and says how much of the run it could judge; a path
// that is itself slow shows up as lateness the witness did not see.

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace devre::test {

class StallWitness {
 public:
  struct Stall {
    std::int64_t from_ns, to_ns;  // system clock: when the core should have woken the witness, when it did
  };

  // `stall_ns`: a wake later than this is a stall. `priority`: SCHED_FIFO (0: normal scheduling).
  explicit StallWitness(std::int64_t stall_ns = 500'000, int priority = 90) : stall_ns_(stall_ns) {
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    for (unsigned c = 0; c < cores; ++c) {
      threads_.emplace_back([this, c, priority] { watch(c, priority); });
    }
  }
  StallWitness(const StallWitness&) = delete;
  StallWitness& operator=(const StallWitness&) = delete;
  ~StallWitness() { stop(); }

  void stop() {
    stop_.store(true);
    for (auto& t : threads_) {
      if (t.joinable()) t.join();
    }
  }

  // After stop(): the stalls of every core, and each wake's lateness [ns].
  const std::vector<Stall>& stalls() const { return stalls_; }
  const std::vector<std::int64_t>& lateness_ns() const { return lateness_; }
  bool realtime() const { return realtime_.load(); }

  // Whether any core stalled within [from_ns - margin_ns, to_ns + margin_ns] (system clock).
  bool stalled(std::int64_t from_ns, std::int64_t to_ns, std::int64_t margin_ns) const {
    for (const Stall& s : stalls_) {
      if (s.to_ns >= from_ns - margin_ns && s.from_ns <= to_ns + margin_ns) return true;
    }
    return false;
  }

  double lateness_quantile(double q) const {
    if (lateness_.empty()) return 0;
    std::vector<std::int64_t> l = lateness_;
    std::sort(l.begin(), l.end());
    return static_cast<double>(l[std::min(l.size() - 1, static_cast<std::size_t>(q * l.size()))]);
  }

 private:
  void watch(unsigned core, int priority) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(core, &set);
    pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    if (priority > 0) {
      sched_param p{};
      p.sched_priority = priority;
      if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) != 0) realtime_.store(false);
    }
    std::vector<Stall> stalls;
    std::vector<std::int64_t> lateness;
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    auto ns = [](const timespec& t) { return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec; };
    while (!stop_.load(std::memory_order_relaxed)) {
      next.tv_nsec += 1'000'000;
      if (next.tv_nsec >= 1'000'000'000) {
        next.tv_nsec -= 1'000'000'000;
        ++next.tv_sec;
      }
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
      timespec now{};
      clock_gettime(CLOCK_MONOTONIC, &now);
      const std::int64_t late = ns(now) - ns(next);
      lateness.push_back(late);
      if (late > stall_ns_) {
        const std::int64_t sys = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                     std::chrono::system_clock::now().time_since_epoch())
                                     .count();
        stalls.push_back({sys - late, sys});
        next = now;  // a stall is one stall, not a burst of late wakes catching up
      }
    }
    std::lock_guard<std::mutex> lock(mutex_);
    stalls_.insert(stalls_.end(), stalls.begin(), stalls.end());
    lateness_.insert(lateness_.end(), lateness.begin(), lateness.end());
  }

  const std::int64_t stall_ns_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> realtime_{true};
  std::mutex mutex_;
  std::vector<Stall> stalls_;
  std::vector<std::int64_t> lateness_;
  std::vector<std::thread> threads_;
};

}  // namespace devre::test
