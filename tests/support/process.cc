#include "process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace devre::test {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string make_temp(const char* tag) {
  std::string tmpl = (std::filesystem::temp_directory_path() / (std::string("devre-test-") + tag + "-XXXXXX")).string();
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  const int fd = ::mkstemp(buf.data());
  if (fd < 0) throw std::runtime_error("mkstemp failed");
  ::close(fd);
  return buf.data();
}

}  // namespace

Process::Process(std::vector<std::string> argv, std::vector<std::string> env)
    : out_path_(make_temp("out")), err_path_(make_temp("err")) {
  std::vector<std::string> environment;
  for (char** e = environ; *e != nullptr; ++e) environment.emplace_back(*e);
  for (auto& e : env) environment.push_back(std::move(e));
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    // Child: signals unblocked (the parent may have blocked them), output to the files.
    sigset_t all;
    sigfillset(&all);
    sigprocmask(SIG_UNBLOCK, &all, nullptr);
    const int out = ::open(out_path_.c_str(), O_WRONLY | O_TRUNC);
    const int err = ::open(err_path_.c_str(), O_WRONLY | O_TRUNC);
    const int null = ::open("/dev/null", O_RDONLY);
    ::dup2(out, 1);
    ::dup2(err, 2);
    ::dup2(null, 0);
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    std::vector<char*> envp;
    for (auto& e : environment) envp.push_back(e.data());
    envp.push_back(nullptr);
    ::execve(args[0], args.data(), envp.data());
    std::fprintf(stderr, "execve %s: %s\n", args[0], std::strerror(errno));
    ::_exit(127);
  }
  running_ = true;
}

Process::~Process() {
  if (running_) {
    signal(SIGKILL);
    wait(std::chrono::seconds(5));
  }
  std::error_code ec;
  std::filesystem::remove(out_path_, ec);
  std::filesystem::remove(err_path_, ec);
}

void Process::signal(int sig) {
  if (running_) ::kill(pid_, sig);
}

bool Process::wait(std::chrono::milliseconds timeout) {
  if (!running_) return true;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      running_ = false;
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return true;
    }
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

std::string Process::out() const { return read_file(out_path_); }
std::string Process::err() const { return read_file(err_path_); }

Result run(std::vector<std::string> argv, std::chrono::milliseconds timeout, std::vector<std::string> env) {
  Process p(std::move(argv), std::move(env));
  if (!p.wait(timeout)) {
    p.signal(SIGKILL);
    p.wait(std::chrono::seconds(5));
    return {-1, p.out(), p.err() + "\n(killed after timeout)"};
  }
  return {p.exit_code(), p.out(), p.err()};
}

std::string domain() {
  const char* d = std::getenv("DEVRE_TEST_DOMAIN");
  if (d == nullptr) throw std::runtime_error("DEVRE_TEST_DOMAIN is not set: run the test through ctest");
  return d;
}

}  // namespace devre::test
