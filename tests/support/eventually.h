#pragma once
// Waiting in tests without sleeping blindly: eventually(pred) polls until pred() holds or the
// timeout passes, and returns whether it held. Use it wherever a test waits for discovery, a
// sample or a state; a fixed sleep used as synchronisation is a flaky test waiting to happen.

#include <chrono>
#include <thread>

namespace devre::test {

template <typename Pred>
bool eventually(Pred&& pred, std::chrono::milliseconds timeout = std::chrono::seconds(5),
                std::chrono::milliseconds poll = std::chrono::milliseconds(5)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(poll);
  }
  return pred();
}

// Takes samples from `reader` until done(all samples so far) holds or the timeout passes, and
// returns them all: a collection that ends when it has what the test needs, not after a guess.
template <typename Reader, typename Done>
auto collect(Reader& reader, Done&& done, std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
  decltype(reader.take()) all;
  eventually(
      [&] {
        for (auto& s : reader.take()) all.push_back(std::move(s));
        return done(all);
      },
      timeout);
  return all;
}

}  // namespace devre::test
