#include "devre/runtime/install.h"

#include <cstdlib>
#include <system_error>

namespace devre::install {

namespace fs = std::filesystem;

fs::path executable() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path{} : exe;
}

fs::path data_dir() {
  if (const char* env = std::getenv("DEVRE_DATA_DIR"); env != nullptr && *env != '\0') return fs::path(env);
  const fs::path exe = executable();
  if (exe.empty()) return {};
  return (exe.parent_path().parent_path() / "share" / "devre").lexically_normal();
}

std::optional<fs::path> find_scenario(const std::string& name) {
  std::error_code ec;
  if (fs::is_regular_file(name, ec)) return fs::path(name);
  const fs::path given(name);
  if (given.has_parent_path() || name.empty()) return std::nullopt;  // a path, not a name
  const fs::path dir = data_dir() / "scenarios";
  for (const fs::path& candidate : {dir / given, dir / (name + ".yaml")}) {
    if (fs::is_regular_file(candidate, ec)) return candidate;
  }
  return std::nullopt;
}

}  // namespace devre::install
