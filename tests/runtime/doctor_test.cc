// devre doctor: one line per check, FAIL with what to do for what is wrong on this machine (an
// interface that is not here, a domain id out of range, a device that is not plugged in, data
// that are not installed), a warning for a domain that real participants already use.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <regex>
#include <sstream>

#include "devre/runtime/topics.h"
#include "eventually.h"
#include "process.h"

namespace devre {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

// The lines of `devre doctor ARGS` with extra environment `env`, and its exit code.
struct Doctor {
  int exit_code;
  std::vector<std::string> lines;
  std::string all;
  bool has(const std::string& text) const { return all.find(text) != std::string::npos; }
};

Doctor doctor(std::vector<std::string> args, std::vector<std::string> env = {}) {
  args.insert(args.begin(), {DEVRE_EXECUTABLE, "doctor"});
  const auto r = test::run(args, 30s, env);
  Doctor d{r.exit_code, {}, r.out + r.err};
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);) d.lines.push_back(line);
  return d;
}

TEST(Doctor, EveryLineIsOneCheckAndTheExitCodeFollowsTheFailures) {
  const Doctor d = doctor({"--domain", test::domain()});
  ASSERT_GE(d.lines.size(), 8u) << d.all;
  const std::regex check(R"(^(ok  |warn|FAIL|    )  [A-Za-z][A-Za-z0-9_. ]*: .+$)");
  for (std::size_t i = 0; i + 1 < d.lines.size(); ++i)
    EXPECT_TRUE(std::regex_match(d.lines[i], check)) << d.lines[i];
  std::smatch m;
  const std::regex summary(R"(^(\d+) failed, (\d+) warning\(s\)$)");
  ASSERT_TRUE(std::regex_match(d.lines.back(), m, summary)) << d.lines.back();
  int fails = 0;
  for (const auto& l : d.lines) fails += l.rfind("FAIL", 0) == 0 ? 1 : 0;
  EXPECT_EQ(std::stoi(m[1]), fails);
  EXPECT_EQ(d.exit_code, fails == 0 ? 0 : 1) << d.all;
  EXPECT_TRUE(d.has("multicast: ")) << d.all;
  EXPECT_TRUE(d.has("domain " + test::domain() + " is free on this machine")) << d.all;
}

TEST(Doctor, AnInterfaceThatIsNotHereFailsAndSaysWhatToSet) {
  const Doctor d = doctor({"--domain", test::domain()}, {"DEVRE_INTERFACE=203.0.113.77"});
  EXPECT_EQ(d.exit_code, 1);
  EXPECT_TRUE(d.has(
      "FAIL  DEVRE_INTERFACE: 203.0.113.77 is no address of an interface that is up -> set DEVRE_INTERFACE"))
      << d.all;
}

TEST(Doctor, ADomainIdOutOfRangeFails) {
  const Doctor d = doctor({}, {"DEVRE_DOMAIN_ID=999"});
  EXPECT_EQ(d.exit_code, 1);
  EXPECT_TRUE(d.has("FAIL  domain: DEVRE_DOMAIN_ID='999' is not a domain id")) << d.all;
}

TEST(Doctor, ADomainThatRealParticipantsUseIsAWarning) {
  // A real participant on the test's domain: `devre echo` waits for samples that never come.
  test::Process echo(
      {DEVRE_EXECUTABLE, "echo", std::string(topics::kSetpoint.info.name), "--domain", test::domain()});
  Doctor d{};
  ASSERT_TRUE(test::eventually(
      [&] {
        d = doctor({"--domain", test::domain()});
        return d.has("participant(s) on this machine already");
      },
      10s))
      << d.all;
  EXPECT_TRUE(d.has("warn  domain: domain " + test::domain() + " has ")) << d.all;
  EXPECT_EQ(d.exit_code, d.has("FAIL") ? 1 : 0);
  echo.signal(SIGTERM);
  EXPECT_TRUE(echo.wait(5s));
}

TEST(Doctor, ARealDeviceWhosePortIsMissingFailsNamingTheDevice) {
  // real_depth's drivers open out/emulator/* (what `devre emulate` creates): absent in an empty
  // working directory.
  const fs::path cwd = fs::temp_directory_path() / ("devre-doctor-" + std::to_string(::getpid()));
  fs::create_directories(cwd);
  const auto r = test::run(
      {"/bin/sh", "-c",
       "cd '" + cwd.string() + "' && exec '" DEVRE_EXECUTABLE "' doctor --scenario '" +
           std::string(DEVRE_SOURCE_DIR) + "/scenarios/real_depth.yaml' --domain " + test::domain()},
      30s);
  fs::remove_all(cwd);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("FAIL  serial compass1: out/emulator/compass1 does not exist -> plug the device in"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("FAIL  serial thrusters: out/emulator/thrusters does not exist"), std::string::npos)
      << r.out;
}

TEST(Doctor, DataThatAreNotInstalledFail) {
  const Doctor d = doctor({"--domain", test::domain()}, {"DEVRE_DATA_DIR=/nonexistent/devre"});
  EXPECT_EQ(d.exit_code, 1);
  EXPECT_TRUE(d.has("FAIL  data: /nonexistent/devre has no scenarios/ -> reinstall devre")) << d.all;
  // And the build tree's own data are found beside its executable.
  EXPECT_TRUE(doctor({"--domain", test::domain()})
                  .has("ok    data: " + std::string(DEVRE_BINARY_DIR) + "/share/devre ("));
}

}  // namespace
}  // namespace devre
