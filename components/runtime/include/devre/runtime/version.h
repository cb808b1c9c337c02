#pragma once
// What `devre --version` prints: the project's version and the git commit the binary was built
// from (cmake/DevreVersion.cmake stamps them at every build).

#include <string>
#include <string_view>

namespace devre::version {

std::string_view project();      // "0.1.0": CMakeLists.txt's project(VERSION)
std::string_view commit();       // the full commit hash, or "unknown" outside a git checkout
std::string_view commit_date();  // the commit's date, YYYY-MM-DD, or empty
bool dirty();                    // tracked files differed from the commit when it was built

// "devre 0.1.0 (commit 0123456789ab..., 2026-12-23)", ", with local changes" before the ")"
// when dirty().
inline std::string describe() {
  std::string s = "devre " + std::string(project()) + " (commit " + std::string(commit());
  if (!commit_date().empty()) s += ", " + std::string(commit_date());
  if (dirty()) s += ", with local changes";
  return s + ")";
}

}  // namespace devre::version
