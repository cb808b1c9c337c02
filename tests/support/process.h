#pragma once
// Real processes for tests: start the devre executable with arguments, capture its output to
// files, signal it, wait for it with a timeout.

#include <chrono>
#include <string>
#include <vector>

namespace devre::test {

class Process {
 public:
  // Starts `argv[0]` with `argv`, stdout and stderr to temporary files. `env` entries
  // ("NAME=value") are added to the current environment.
  explicit Process(std::vector<std::string> argv, std::vector<std::string> env = {});
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  void signal(int sig);
  // Waits up to `timeout`; returns true if the process exited (then exit_code() is valid).
  bool wait(std::chrono::milliseconds timeout);
  // Exit code, or 128 + signal number if killed by a signal.
  int exit_code() const { return exit_code_; }
  bool running() const { return running_; }
  std::string out() const;
  std::string err() const;
  int pid() const { return pid_; }

 private:
  int pid_ = -1;
  bool running_ = false;
  int exit_code_ = -1;
  std::string out_path_;
  std::string err_path_;
};

// Runs to completion (killed after `timeout`); returns {exit code, stdout, stderr}.
struct Result {
  int exit_code;
  std::string out;
  std::string err;
};
Result run(std::vector<std::string> argv, std::chrono::milliseconds timeout = std::chrono::seconds(30),
           std::vector<std::string> env = {});

// The test's own DDS domain id (DEVRE_TEST_DOMAIN set by CTest), as a string.
std::string domain();

#ifdef DEVRE_EXECUTABLE
// `devre ARGS --domain <the test's> --wait 10`: a command that waits for a running scenario's
// state (`devre fault`, `devre safety`), given 10 s rather than its default 3 for discovery on a
// machine as busy as the test suite makes it.
inline Result devre_on_run(std::vector<std::string> args) {
  args.insert(args.begin(), DEVRE_EXECUTABLE);
  args.insert(args.end(), {"--domain", domain(), "--wait", "10"});
  return run(args, std::chrono::seconds(30));
}
#endif

}  // namespace devre::test
