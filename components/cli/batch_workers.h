#pragma once
// devre batch's workers (cmd_batch.cc): each a `devre run SCENARIO --serve --clock lockstep
// --domain D` process that runs the run directories written to its standard input one after
// another, keeping its participants from run to run, and answers each with the run's exit code on
// a line of its standard output.

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace devre::cli {

struct Worker {
  pid_t pid = -1;
  int to = -1;    // its standard input
  int from = -1;  // its answers
  std::string answer;
  std::optional<std::uint64_t> run;  // the run under way
  std::chrono::steady_clock::time_point started;
};

// Starts `args` as a worker in a process group of its own (a terminal's Ctrl-C reaches the
// campaign alone, which stops its runs and keeps none of them as a result; a run that got the
// signal itself would end early with exit 0 and be judged as if it had run to its end), its
// standard error to /dev/null (a run's output goes to its run.log). False with errno on failure.
bool start_worker(Worker& worker, const std::vector<std::string>& args);
// Closes a worker's pipes and waits for it to exit; its exit status as a run's exit code (128 +
// the signal that killed it).
int end_worker(Worker& worker);
// Reads what a worker has said since; the exit code of the run it finished (nullopt: not yet), or
// the worker's own exit status when it died in the run (then it is ended).
std::optional<int> read_answer(Worker& worker);

}  // namespace devre::cli
