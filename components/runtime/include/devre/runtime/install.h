#pragma once
// Where devre finds the data it ships with: the console's page, the example scenarios, vehicles,
// rule files and worlds. The build tree and an install prefix have the same layout,
//   PREFIX/bin/devre
//   PREFIX/share/devre/console/     the console's page (bundled by the build)
//   PREFIX/share/devre/scenarios/   the shipped scenarios (with their vehicles/, rules/, missions/)
//   PREFIX/share/devre/worlds/      the worlds they name
// so the data are found from the executable's own path, never from a path compiled into it: a
// package unpacked anywhere (dpkg -x into a throw-away root) runs from its own files.

#include <filesystem>
#include <optional>
#include <string>

namespace devre::install {

// The running executable (/proc/self/exe), resolved.
std::filesystem::path executable();

// $DEVRE_DATA_DIR when set, else <executable's directory>/../share/devre.
std::filesystem::path data_dir();

// A scenario named on the command line: the path itself when it exists; else, for a bare name
// ("virtual_depth" or "virtual_depth.yaml"), the shipped scenario of that name in
// data_dir()/scenarios. nullopt when neither exists.
std::optional<std::filesystem::path> find_scenario(const std::string& name);

}  // namespace devre::install
