// devre installed and packaged: `devre --version` names the commit of the checkout, `cmake
// --install` under a throw-away prefix gives a devre that runs experiment 1 from its installed
// files, and deploy/package.sh's Debian package has runtime-only Depends, installs (apt-get
// --simulate) and, unpacked into a throw-away root with the source tree hidden, runs experiment 1
// to the same bytes as the build tree.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <regex>
#include <string>

#include "process.h"
#include "run_files.h"

namespace devre {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const fs::path kSource = DEVRE_SOURCE_DIR;
const fs::path kBuild = DEVRE_BINARY_DIR;

// A tool found on the PATH (test::run executes its argv[0] as a path).
test::Result tool(std::vector<std::string> argv, std::chrono::milliseconds timeout = 60s,
                  std::vector<std::string> env = {}) {
  argv.insert(argv.begin(), "/usr/bin/env");
  return test::run(argv, timeout, std::move(env));
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

// A scratch directory, removed at the end of the test.
struct Scratch {
  fs::path dir;
  explicit Scratch(const std::string& name)
      : dir(fs::temp_directory_path() / ("devre-" + name + "-" + std::to_string(::getpid()))) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
};

// Experiment 1 in lockstep by `devre` with cwd `dir`, the scenario named rather than given as a
// path (the shipped one is found beside the executable), under `wrapper` (a command that runs its
// arguments); the depth.csv it leaves.
std::string experiment1(const std::string& devre, const fs::path& dir,
                        std::vector<std::string> wrapper = {}) {
  wrapper.insert(wrapper.end(), {"sh", "-c",
                                 "cd '" + dir.string() + "' && exec '" + devre +
                                     "' run virtual_depth --clock lockstep --domain " + test::domain()});
  const auto r = tool(wrapper, 120s);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return test::read_file(dir / "out" / "virtual_depth" / "depth.csv");
}

std::string head_commit() {
  const auto r = tool({"git", "-C", kSource.string(), "rev-parse", "HEAD"}, 10s);
  return r.exit_code == 0 ? trim(r.out) : "";
}

TEST(Install, VersionNamesTheProjectAndTheCommitOfTheCheckout) {
  const auto r = test::run({DEVRE_EXECUTABLE, "--version"}, 10s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(^devre \d+\.\d+\.\d+ \(commit )"))) << r.out;
  const std::string head = head_commit();
  if (head.empty()) GTEST_SKIP() << "not a git checkout";
  EXPECT_NE(r.out.find(head), std::string::npos)
      << "built from another commit than HEAD " << head << ": " << r.out;
}

TEST(Install, AnUnknownScenarioNameIsOneLineNamingWhereItWasLookedFor) {
  const auto r = test::run({DEVRE_EXECUTABLE, "run", "no_such_scenario"}, 10s);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no scenario file 'no_such_scenario' here, nor a shipped one in "), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("share/devre/scenarios"), std::string::npos) << r.err;
}

TEST(Install, CmakeInstallGivesADevreThatRunsFromItsInstalledFiles) {
  Scratch prefix("prefix");
  Scratch reference("ref");
  Scratch cwd("cwd");
  const auto inst = tool({"cmake", "--install", kBuild.string(), "--prefix", prefix.dir.string()}, 120s);
  ASSERT_EQ(inst.exit_code, 0) << inst.err;
  for (const char* f :
       {"bin/devre", "share/devre/console/index.html", "share/devre/console/console.js",
        "share/devre/scenarios/virtual_depth.yaml", "share/devre/scenarios/vehicles/garbi.yaml",
        "share/devre/worlds/dock.yaml", "lib/systemd/system/devre-site@.service",
        "lib/systemd/system/devre-discovery@.service", "share/bash-completion/completions/devre",
        "etc/devre/devre.env"}) {
    EXPECT_TRUE(fs::exists(prefix.dir / f)) << f;
  }
  const std::string devre = (prefix.dir / "bin" / "devre").string();
  const auto doctor = test::run({devre, "doctor"}, 30s);
  EXPECT_NE(doctor.out.find("ok    data: " + (prefix.dir / "share" / "devre").string()), std::string::npos)
      << doctor.out;
  // The shell completion, sourced from the prefix, completes subcommands and their options.
  const std::string completion =
      (prefix.dir / "share" / "bash-completion" / "completions" / "devre").string();
  const auto complete =
      tool({"bash", "-c",
            "PATH='" + (prefix.dir / "bin").string() + "':$PATH; source '" + completion +
                "'; COMP_WORDS=(devre do); COMP_CWORD=1; _devre; echo \"${COMPREPLY[*]}\"; "
                "COMP_WORDS=(devre batch --sl); COMP_CWORD=2; _devre; echo \"${COMPREPLY[*]}\""});
  EXPECT_EQ(complete.out, "doctor\n--slice --slices --slurm\n") << complete.err;
  // The installed devre runs experiment 1 to the same bytes as the build tree's.
  const std::string installed = experiment1(devre, cwd.dir);
  const std::string built = experiment1(DEVRE_EXECUTABLE, reference.dir);
  ASSERT_GT(built.size(), 1000u);
  EXPECT_TRUE(installed == built) << "depth.csv differs: " << installed.size() << " against " << built.size()
                                  << " bytes";
}

// The control fields of a .deb: `dpkg-deb --field DEB FIELD`.
std::string field(const fs::path& deb, const std::string& name) {
  return trim(tool({"dpkg-deb", "--field", deb.string(), name}, 10s).out);
}

TEST(Package, TheDebianPackageHasRuntimeDependsOnlyAndRunsFromAThrowAwayRoot) {
  if (tool({"sh", "-c", "command -v dpkg-shlibdeps"}, 5s).exit_code != 0) GTEST_SKIP() << "no dpkg-dev";
  Scratch out("deb");
  const auto pkg = test::run({(kSource / "deploy" / "package.sh").string(), "--no-build", out.dir.string()},
                             300s, {"BUILD_DIR=" + kBuild.string()});
  ASSERT_EQ(pkg.exit_code, 0) << pkg.out << pkg.err;
  std::vector<fs::path> debs;
  for (const auto& e : fs::directory_iterator(out.dir)) {
    if (e.path().extension() == ".deb") debs.push_back(e.path());
  }
  ASSERT_EQ(debs.size(), 1u) << pkg.out;
  const fs::path deb = debs[0];
  const std::string version = field(deb, "Version");
  EXPECT_EQ(deb.filename().string(), "devre_" + version + "_amd64.deb");
  EXPECT_EQ(field(deb, "Package"), "devre");
  EXPECT_EQ(field(deb, "Architecture"), "amd64");
  EXPECT_TRUE(std::regex_match(version, std::regex(R"(\d+\.\d+\.\d+)"))) << version;
  const std::string depends = field(deb, "Depends");
  EXPECT_NE(depends.find("libfastrtps"), std::string::npos) << depends;
  EXPECT_NE(depends.find("libyaml-cpp"), std::string::npos) << depends;
  EXPECT_FALSE(
      std::regex_search(depends, std::regex(R"(-dev\b|java|jre|jdk|chromium|nodejs|npm|g\+\+|gcc \(|cmake)")))
      << depends;
  const std::string listing = tool({"dpkg-deb", "--contents", deb.string()}, 30s).out;
  for (const char* f :
       {"./usr/bin/devre", "./usr/share/devre/console/index.html",
        "./usr/share/devre/scenarios/lab_depth.yaml", "./usr/lib/systemd/system/devre-site@.service",
        "./etc/devre/devre.env", "./usr/share/bash-completion/completions/devre"}) {
    EXPECT_NE(listing.find(f), std::string::npos) << f << " not in the package";
  }
  EXPECT_EQ(listing.find("/work/"), std::string::npos) << "a build path in the package";
  Scratch control("control");
  ASSERT_EQ(tool({"dpkg-deb", "--control", deb.string(), control.dir.string()}, 10s).exit_code, 0);
  EXPECT_EQ(trim(test::read_file(control.dir / "conffiles")), "/etc/devre/devre.env");

  // The units parse as systemd reads them (an instance of each template), with nothing to say.
  if (tool({"sh", "-c", "command -v systemd-analyze"}, 5s).exit_code == 0) {
    Scratch units("units");
    Scratch unpacked("unpacked");
    ASSERT_EQ(tool({"dpkg-deb", "--extract", deb.string(), unpacked.dir.string()}, 60s).exit_code, 0);
    for (const auto& [unit, instance] : {std::pair{"devre-site@.service", "devre-site@onboard.service"},
                                         std::pair{"devre-discovery@.service", "devre-discovery@0.service"}}) {
      fs::copy_file(unpacked.dir / "usr/lib/systemd/system" / unit, units.dir / instance);
      const auto v = tool({"systemd-analyze", "verify", (units.dir / instance).string()}, 30s);
      EXPECT_EQ(v.exit_code, 0) << unit << ": " << v.out << v.err;
      EXPECT_EQ(v.out + v.err, "") << unit;
    }
  }

  // apt resolves every Depends from Debian's archive (or what is installed).
  const auto apt = tool({"apt-get", "install", "--simulate", "--no-install-recommends", deb.string()}, 120s);
  EXPECT_EQ(apt.exit_code, 0) << apt.out << apt.err;
  EXPECT_NE(apt.out.find("Inst devre "), std::string::npos) << apt.out;

  // Unpacked into a throw-away root: --version, and experiment 1 from the package's files only.
  Scratch root("root");
  Scratch cwd("pkgcwd");
  Scratch reference("pkgref");
  ASSERT_EQ(tool({"dpkg-deb", "--extract", deb.string(), root.dir.string()}, 60s).exit_code, 0);
  const std::string devre = (root.dir / "usr" / "bin" / "devre").string();
  const auto v = test::run({devre, "--version"}, 10s);
  EXPECT_EQ(v.exit_code, 0) << v.err;
  const std::string head = head_commit();
  if (!head.empty()) {
    EXPECT_NE(v.out.find(head), std::string::npos) << v.out;
  }
  // As root, the checkout (the build tree with it) is hidden under an empty tmpfs in a mount
  // namespace of the run's own: nothing of the source tree can be read.
  std::vector<std::string> hide;
  if (::geteuid() == 0) {
    hide = {"unshare",
            "--mount",
            "--propagation",
            "private",
            "sh",
            "-c",
            "mount -t tmpfs tmpfs '" + kSource.string() + "' && test ! -e '" +
                (kSource / "CMakeLists.txt").string() + "' && exec \"$@\"",
            "hide"};
  }
  const std::string packaged = experiment1(devre, cwd.dir, hide);
  const std::string built = experiment1(DEVRE_EXECUTABLE, reference.dir);
  ASSERT_GT(built.size(), 1000u);
  EXPECT_TRUE(packaged == built) << "depth.csv differs: " << packaged.size() << " against " << built.size()
                                 << " bytes";
}

}  // namespace
}  // namespace devre
