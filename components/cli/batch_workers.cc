#include "batch_workers.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>

namespace devre::cli {

bool start_worker(Worker& w, const std::vector<std::string>& args) {
  int in[2], out[2];
  if (::pipe2(in, O_CLOEXEC) != 0) return false;
  if (::pipe2(out, O_CLOEXEC) != 0) {
    ::close(in[0]);
    ::close(in[1]);
    return false;
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    for (int fd : {in[0], in[1], out[0], out[1]}) ::close(fd);
    return false;
  }
  if (pid == 0) {
    ::setpgid(0, 0);
    ::dup2(in[0], 0);
    ::dup2(out[1], 1);
    // Its own words between runs are nobody's: the campaign's terminal shows its progress bar.
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) ::dup2(null, 2);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(in[0]);
  ::close(out[1]);
  w = Worker{};
  w.pid = pid;
  w.to = in[1];
  w.from = out[0];
  return true;
}

int end_worker(Worker& w) {
  if (w.to >= 0) ::close(w.to);
  if (w.from >= 0) ::close(w.from);
  int status = 0;
  int code = 0;
  if (w.pid > 0 && ::waitpid(w.pid, &status, 0) == w.pid) code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  w = Worker{};
  return code;
}

std::optional<int> read_answer(Worker& w) {
  char buf[64];
  const ssize_t got = ::read(w.from, buf, sizeof buf);
  if (got <= 0) return end_worker(w);  // it died in the run: a crash, or a step that hung
  w.answer.append(buf, static_cast<std::size_t>(got));
  const auto nl = w.answer.find('\n');
  if (nl == std::string::npos) return std::nullopt;
  const int code = std::atoi(w.answer.substr(0, nl).c_str());
  w.answer.erase(0, nl + 1);
  w.run.reset();
  return code;
}

}  // namespace devre::cli
