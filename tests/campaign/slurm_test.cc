// `devre batch --slurm` against a real one-node Slurm: Debian's munged, slurmctld and slurmd,
// started here as root with a private configuration (their own key, socket, ports and spool in a
// scratch directory; nothing of the machine's own). The campaign goes in as a job array of three
// tasks and a merge job; its summary must be the one the same campaign gives on this machine.
// Skipped, not passed, where Slurm cannot start (not root, the packages missing).

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>

#include "eventually.h"
#include "process.h"
#include "run_files.h"

namespace devre {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kDevre = DEVRE_EXECUTABLE;
const fs::path kData = fs::path(DEVRE_SOURCE_DIR) / "tests/data/campaigns";

std::optional<std::string> program(const std::string& name) {
  for (const char* dir : {"/usr/sbin", "/usr/bin", "/sbin", "/bin"}) {
    const fs::path p = fs::path(dir) / name;
    if (fs::exists(p)) return p.string();
  }
  return std::nullopt;
}

std::string hostname() {
  char h[256] = {};
  ::gethostname(h, sizeof h - 1);
  std::string s(h);
  return s.substr(0, s.find('.'));
}

TEST(Slurm, ACampaignAsAJobArrayGivesTheSummaryItGivesHere) {
  if (::geteuid() != 0) GTEST_SKIP() << "Slurm's daemons are started as root; this test runs as uid " << ::geteuid();
  for (const char* p : {"munged", "slurmctld", "slurmd", "sbatch", "sinfo", "scancel"}) {
    if (!program(p)) GTEST_SKIP() << p << " is not installed (Debian: munge, slurmctld, slurmd, slurm-client)";
  }
  const fs::path t = fs::temp_directory_path() / ("devre-slurm-" + std::to_string(::getpid()));
  fs::remove_all(t);
  fs::create_directories(t / "state");
  fs::create_directories(t / "spool");
  fs::permissions(t, fs::perms::owner_all);
  {
    std::ofstream key(t / "munge.key", std::ios::binary);
    std::random_device rd;
    for (int i = 0; i < 1024; ++i) key.put(static_cast<char>(rd()));
  }
  fs::permissions(t / "munge.key", fs::perms::owner_read);
  const std::string socket = (t / "munge.sock").string();
  test::Process munged({*program("munged"), "--foreground", "--force", "--key-file=" + (t / "munge.key").string(),
                        "--socket=" + socket, "--pid-file=" + (t / "munged.pid").string(),
                        "--log-file=" + (t / "munged.log").string(), "--seed-file=" + (t / "munged.seed").string()});
  ASSERT_TRUE(test::eventually([&] { return fs::exists(socket) || !munged.running(); }, 10s));
  if (!fs::exists(socket)) GTEST_SKIP() << "munged did not start: " << munged.err() << test::read_file(t / "munged.log");

  const std::string host = hostname();
  const fs::path conf = t / "slurm.conf";
  {
    std::ofstream c(conf);
    c << "ClusterName=devretest\nSlurmctldHost=" << host << "\nSlurmctldPort=16817\nSlurmdPort=16818\n"
      << "SlurmUser=root\nSlurmdUser=root\nAuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket=" << socket << "\n"
      << "StateSaveLocation=" << (t / "state").string() << "\nSlurmdSpoolDir=" << (t / "spool").string() << "\n"
      << "SlurmctldPidFile=" << (t / "slurmctld.pid").string() << "\nSlurmdPidFile=" << (t / "slurmd.pid").string() << "\n"
      << "SlurmctldLogFile=" << (t / "slurmctld.log").string() << "\nSlurmdLogFile=" << (t / "slurmd.log").string() << "\n"
      << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\nSelectType=select/cons_tres\n"
      << "SelectTypeParameters=CR_CPU\nSchedulerType=sched/backfill\nJobAcctGatherType=jobacct_gather/none\n"
      << "AccountingStorageType=accounting_storage/none\nJobCompType=jobcomp/none\nMpiDefault=none\n"
      << "ReturnToService=2\nSlurmdTimeout=60\n"
      << "NodeName=" << host << " CPUs=2 State=UNKNOWN\n"
      << "PartitionName=devre Nodes=" << host << " Default=YES MaxTime=INFINITE State=UP\n";
  }
  const std::vector<std::string> env{"SLURM_CONF=" + conf.string()};
  test::Process ctld({*program("slurmctld"), "-D", "-i", "-f", conf.string()}, env);
  test::Process slurmd({*program("slurmd"), "-D", "-f", conf.string()}, env);
  const bool idle = test::eventually(
      [&] {
        const auto r = test::run({*program("sinfo"), "-h", "-o", "%t"}, 10s, env);
        return r.exit_code == 0 && r.out.find("idle") != std::string::npos;
      },
      60s);
  if (!idle) {
    GTEST_SKIP() << "Slurm's node did not come up: slurmctld: " << ctld.err() << test::read_file(t / "slurmctld.log")
                 << " slurmd: " << slurmd.err() << test::read_file(t / "slurmd.log");
  }

  const fs::path out = t / "campaign";
  const auto submit = test::run({kDevre, "batch", (kData / "short_exp1.yaml").string(), "--slurm", "--slices", "3", "--out",
                                 out.string(), "--domain", test::domain()},
                                30s, env);
  ASSERT_EQ(submit.exit_code, 0) << submit.err;
  EXPECT_NE(submit.err.find("3 tasks"), std::string::npos) << submit.err;
  std::istringstream ids(submit.out);
  std::string array_id, merge_id;
  ids >> array_id >> merge_id;
  ASSERT_FALSE(merge_id.empty()) << submit.out;
  // The merge job writes the summary once every task has ended.
  const bool merged = test::eventually([&] { return fs::exists(out / "report.html"); }, 180s);
  if (!merged) test::run({*program("scancel"), array_id, merge_id}, 10s, env);
  ASSERT_TRUE(merged) << test::read_file(out / "slurm/task-0.log") << test::read_file(out / "slurm/merge.log") << test::read_file(t / "slurmctld.log");
  const auto j = nlohmann::json::parse(test::read_file(out / "summary.json"));
  EXPECT_EQ(j["finished"], 6);
  // Each task ran its slice (K mod 3), in its own log.
  for (int i = 0; i < 3; ++i) {
    const std::string log = test::read_file(out / ("slurm/task-" + std::to_string(i) + ".log"));
    EXPECT_NE(log.find("slice " + std::to_string(i) + "/3: 2 runs"), std::string::npos) << log;
  }
  // The same campaign on this machine gives the same summary.
  const fs::path here = t / "here";
  const auto local = test::run({kDevre, "batch", (kData / "short_exp1.yaml").string(), "--out", here.string(), "--domain",
                                test::domain()},
                               240s);
  ASSERT_LE(local.exit_code, 1) << local.err;
  EXPECT_EQ(test::read_file(out / "summary.csv"), test::read_file(here / "summary.csv"));
  ctld.signal(SIGTERM);
  slurmd.signal(SIGTERM);
  munged.signal(SIGTERM);
  ctld.wait(10s);
  slurmd.wait(10s);
  munged.wait(10s);
  fs::remove_all(t);
}

}  // namespace
}  // namespace devre
