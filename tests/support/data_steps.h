#pragma once
// An overrides file (devre run --overrides) that puts experiment 1's and 2's reaction chain on
// data-triggered steps: navigation on each sensor sample, the low level on each estimate, the
// propellers on each command. Written into the test's working directory.

#include <filesystem>
#include <fstream>

namespace devre::test {

inline std::filesystem::path data_steps_overrides() {
  const auto file = std::filesystem::current_path() / "data_steps.overrides.yaml";
  std::ofstream(file) << "set:\n  components.navigation.step: data\n  components.lowlevel.step: data\n"
                         "  actuators.thrusters.step: data\n";
  return file;
}

}  // namespace devre::test
