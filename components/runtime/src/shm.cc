#include "devre/runtime/shm.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "devre/runtime/pattern.h"

namespace devre {
namespace {

// True if some live process holds a lock on `path` (exclusive or shared).
bool is_locked(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return true;  // cannot tell: leave it alone
  const bool locked = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
  if (!locked) ::flock(fd, LOCK_UN);
  ::close(fd);
  return locked;
}

void remove_file(const std::filesystem::path& path, ShmCleanReport& report) {
  std::error_code ec;
  if (std::filesystem::remove(path, ec)) report.removed.push_back(path.filename().string());
}

}  // namespace

ShmCleanReport clean_stale_shm(const std::filesystem::path& dir) {
  ShmCleanReport report;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return report;
  // Segments: fastrtps_<16 hex>, lock fastrtps_<16 hex>_el.
  // Ports: fastrtps_port<N>, mutex sem.fastrtps_port<N>_mutex, lock fastrtps_port<N>_el or _sl.
  static const Pattern kSegmentLock("^fastrtps_([0-9a-f]{16})_el$");
  static const Pattern kPortLock("^fastrtps_port([0-9]{1,5})_(el|sl)$");
  std::vector<std::filesystem::path> entries;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) entries.push_back(e.path());
  for (const auto& path : entries) {
    const std::string name = path.filename().string();
    if (const auto m = kSegmentLock.match(name)) {
      if (is_locked(path)) {
        ++report.in_use;
        continue;
      }
      remove_file(dir / ("fastrtps_" + (*m)[1]), report);
      remove_file(path, report);
    } else if (const auto p = kPortLock.match(name)) {
      if (is_locked(path)) {
        ++report.in_use;
        continue;
      }
      const std::string port = "fastrtps_port" + (*p)[1];
      remove_file(dir / port, report);
      remove_file(dir / ("sem." + port + "_mutex"), report);
      remove_file(path, report);
    }
  }
  return report;
}

}  // namespace devre
