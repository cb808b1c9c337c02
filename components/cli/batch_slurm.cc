// devre batch --slurm: the scripts of a campaign's job array and merge job, and their submission.

#include "batch_slurm.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

namespace devre::cli {
namespace {

namespace fs = std::filesystem;

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// Runs `args` and gives its standard output; nullopt if it could not run or failed.
std::optional<std::string> capture(const std::vector<std::string>& args, std::string& err) {
  int out_pipe[2], err_pipe[2];
  if (::pipe(out_pipe) != 0 || ::pipe(err_pipe) != 0) return std::nullopt;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(out_pipe[1], 1);
    ::dup2(err_pipe[1], 2);
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execvp(argv[0], argv.data());
    std::fprintf(stderr, "cannot run %s: %s\n", argv[0], std::strerror(errno));
    ::_exit(127);
  }
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = ::read(out_pipe[0], buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  for (ssize_t n; (n = ::read(err_pipe[0], buf, sizeof buf)) > 0;) err.append(buf, static_cast<std::size_t>(n));
  ::close(out_pipe[0]);
  ::close(err_pipe[0]);
  int status = 0;
  if (pid < 0 || ::waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return std::nullopt;
  return out;
}

}  // namespace

int submit_slurm(const campaign::Campaign& c, const fs::path& campaign_file, const fs::path& out, const std::string& exe,
                 int slices, long long runs, int domain, const std::vector<std::string>& sbatch) {
  const fs::path dir = out / "slurm";
  fs::create_directories(dir);
  fs::create_directories(out / "runs");
  // Tasks that share a node need domains of their own: task I takes DOMAIN + 2 (I mod 40), two
  // job slots each (a task's --jobs is its CPUs, two by default).
  std::ostringstream array;
  array << "#!/bin/bash\n"
        << "# Campaign " << c.name() << " (" << campaign_file.string() << "): task I of the array runs the runs K\n"
        << "# with K mod " << slices << " = I into " << out.string() << "/runs/K/. Written by devre batch --slurm.\n"
        << "#SBATCH --job-name=devre-" << c.name() << "\n"
        << "#SBATCH --array=0-" << slices - 1 << "\n"
        << "#SBATCH --cpus-per-task=2\n"
        << "#SBATCH --output=" << (dir / "task-%a.log").string() << "\n"
        << "set -eu\n"
        << "i=${SLURM_ARRAY_TASK_ID}\n"
        << "exec " << shell_quote(exe) << " batch " << shell_quote(campaign_file.string()) << " --out "
        << shell_quote(out.string()) << " --slice \"$i/" << slices << "\" --jobs \"${SLURM_CPUS_PER_TASK:-2}\""
        << (runs > 0 ? " --runs " + std::to_string(runs) : std::string()) << " --domain $((" << domain
        << " + 2 * (i % 40)))\n";
  std::ostringstream merge;
  merge << "#!/bin/bash\n"
        << "# The summary of campaign " << c.name() << " once every task of its array has ended.\n"
        << "#SBATCH --job-name=devre-" << c.name() << "-merge\n"
        << "#SBATCH --output=" << (dir / "merge.log").string() << "\n"
        << "exec " << shell_quote(exe) << " batch " << shell_quote(campaign_file.string()) << " --merge "
        << shell_quote(out.string()) << "\n";
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"array.sh", array.str()}, {"merge.sh", merge.str()}}) {
    std::ofstream f(dir / name);
    f << text;
    if (!f) {
      std::cerr << "devre batch: cannot write " << (dir / name).string() << '\n';
      return 1;
    }
  }
  if (domain + 2 * std::min(slices - 1, 39) + 1 > 232) {
    std::cerr << "devre batch: --domain " << domain << " with " << slices << " slices passes domain 232\n";
    return 2;
  }
  std::vector<std::string> first{"sbatch", "--parsable"};
  first.insert(first.end(), sbatch.begin(), sbatch.end());
  first.push_back((dir / "array.sh").string());
  std::string err;
  const auto id = capture(first, err);
  if (!id) {
    std::cerr << "devre batch: sbatch refused the job array: " << (err.empty() ? "no output" : err.substr(0, err.find('\n')))
              << '\n';
    return 1;
  }
  const std::string array_id = id->substr(0, id->find_first_of(";\n"));
  std::vector<std::string> second{"sbatch", "--parsable", "--dependency=afterany:" + array_id};
  second.insert(second.end(), sbatch.begin(), sbatch.end());
  second.push_back((dir / "merge.sh").string());
  err.clear();
  const auto merge_id = capture(second, err);
  if (!merge_id) {
    std::cerr << "devre batch: sbatch refused the merge job: " << err.substr(0, err.find('\n')) << '\n';
    return 1;
  }
  const std::string mid = merge_id->substr(0, merge_id->find_first_of(";\n"));
  std::cerr << "devre batch: " << c.name() << ": job array " << array_id << " (" << slices << " tasks) and merge job " << mid
            << " submitted; watch them with `squeue -j " << array_id << "," << mid << "`; the summary: "
            << (out / "report.html").string() << " once " << mid << " has ended\n";
  std::cout << array_id << ' ' << mid << '\n';
  return 0;
}

}  // namespace devre::cli
