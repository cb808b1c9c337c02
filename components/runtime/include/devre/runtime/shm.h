#pragma once
// Fast DDS's shared-memory transport keeps its segments and ports as files in /dev/shm. A process
// that dies without deleting its participants leaves them behind. Each such file has a lock file
// that its owner holds while alive: a lock file nobody holds marks a zombie, removed here before
// the first participant of a process is created.

#include <filesystem>
#include <string>
#include <vector>

namespace devre {

struct ShmCleanReport {
  std::vector<std::string> removed;  // file names removed
  int in_use = 0;                    // segments and ports whose owner is alive
};

ShmCleanReport clean_stale_shm(const std::filesystem::path& dir = "/dev/shm");

}  // namespace devre
