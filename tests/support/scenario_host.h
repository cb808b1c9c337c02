#pragma once
// A test fixture that hosts every component of a scenario file in this process, each its own
// DDS participant on the test's domain, for the duration of one test.

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <optional>

#include "devre/runtime/host.h"
#include "process.h"
#include "registry.h"

namespace devre::test {

class ScenarioHostTest : public ::testing::Test {
 protected:
  // The scenario, relative to the source tree.
  explicit ScenarioHostTest(std::filesystem::path scenario, double heartbeat_period_s = 1.0)
      : path_(std::filesystem::path(DEVRE_SOURCE_DIR) / scenario), heartbeat_period_s_(heartbeat_period_s) {}

  void SetUp() override {
    scenario_ = Scenario::load(path_, builtin_registry());
    host_ = std::make_unique<ComponentHost>(instantiate(*scenario_, builtin_registry()),
                                            HostOptions{domain_id(), Network::kLocal, heartbeat_period_s_});
    host_->start();
    ASSERT_FALSE(host_->failed());
  }
  void TearDown() override {
    host_->request_stop();
    host_->join();
  }
  static int domain_id() { return std::stoi(domain()); }

  std::filesystem::path path_;
  double heartbeat_period_s_;
  std::shared_ptr<Scenario> scenario_;
  std::unique_ptr<ComponentHost> host_;
};

// The newest sample a reader has, taking what arrived since the last call.
template <typename T>
std::optional<T> last_of(Reader<T>& reader) {
  auto samples = reader.take();
  return samples.empty() ? reader.latest() : std::optional<T>(samples.back());
}

}  // namespace devre::test
