// The scenario loader, in-process and through `devre check`: valid scenarios load, and every
// malformed scenario under tests/data/malformed fails with exit code 2 and a one-line message
// that names the file, the line and the key announced in the file's first comment
// ("# expect: LINE KEY", optionally "# expect-file: NAME" when the error is in an included file).

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>

#include "devre/runtime/scenario.h"
#include "process.h"
#include "registry.h"

namespace devre {
namespace {

const std::filesystem::path kSource = DEVRE_SOURCE_DIR;

struct Expectation {
  std::filesystem::path file;
  int line = 0;
  std::string key;
  std::string error_file;
};

std::vector<Expectation> malformed_cases() {
  std::vector<Expectation> out;
  for (const auto& entry : std::filesystem::directory_iterator(kSource / "tests/data/malformed")) {
    std::ifstream in(entry.path());
    std::string first;
    std::getline(in, first);
    std::smatch m;
    if (!std::regex_match(first, m, std::regex(R"(# expect: (\d+) (\S+))"))) continue;  // an included helper file
    Expectation e{entry.path(), std::stoi(m[1]), m[2], entry.path().filename().string()};
    std::string second;
    std::getline(in, second);
    if (std::regex_match(second, m, std::regex(R"(# expect-file: (\S+))"))) e.error_file = m[1];
    out.push_back(e);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.file < b.file; });
  return out;
}

TEST(MalformedScenarios, ThereAreAtLeastFifteen) { EXPECT_GE(malformed_cases().size(), 15u); }

TEST(MalformedScenarios, CheckExitsTwoWithFileLineAndKey) {
  for (const auto& c : malformed_cases()) {
    SCOPED_TRACE(c.file.filename().string());
    const auto r = test::run({DEVRE_EXECUTABLE, "check", c.file.string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    // One line, starting with FILE:LINE:COL: KEY:
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    const std::regex format(R"(^(\S+):(\d+):(\d+): (\S+): .+\n$)");
    std::smatch m;
    ASSERT_TRUE(std::regex_match(r.err, m, format)) << r.err;
    EXPECT_EQ(std::filesystem::path(m[1].str()).filename().string(), c.error_file) << r.err;
    EXPECT_EQ(std::stoi(m[2]), c.line) << r.err;
    EXPECT_EQ(m[4].str(), c.key) << r.err;
  }
}

TEST(MalformedScenarios, InProcessLoadGivesTheSameError) {
  for (const auto& c : malformed_cases()) {
    SCOPED_TRACE(c.file.filename().string());
    try {
      auto s = Scenario::load(c.file, builtin_registry());
      instantiate(*s, builtin_registry());
      ADD_FAILURE() << "no error";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_EQ(e.key(), c.key) << e.what();
    }
  }
}

TEST(Scenarios, EveryShippedScenarioChecks) {
  std::vector<std::string> argv{DEVRE_EXECUTABLE, "check"};
  for (const auto& entry : std::filesystem::directory_iterator(kSource / "scenarios")) {
    if (entry.path().extension() == ".yaml") argv.push_back(entry.path().string());
  }
  ASSERT_GT(argv.size(), 2u);
  const auto r = test::run(argv);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), static_cast<long>(argv.size() - 2)) << r.out;
}

TEST(Scenarios, SmokeLoadsWithKindsAndDefaults) {
  auto s = Scenario::load(kSource / "scenarios/smoke.yaml", builtin_registry());
  EXPECT_EQ(s->name(), "smoke");
  ASSERT_EQ(s->instances().size(), 2u);
  EXPECT_EQ(s->instance("clock")->kind, "clock");
  EXPECT_EQ(s->instance("monitor")->role, Role::kControl);
  EXPECT_EQ(s->network(), Network::kLocal);
  EXPECT_EQ(s->domain_id(), 0);
}

TEST(Scenarios, KindDefaultsToTheNameWithoutTrailingDigits) {
  const auto dir = std::filesystem::temp_directory_path() / "devre-scenario-test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "s.yaml") << "name: two_clocks\ncomponents:\n  clock1: {}\n  clock2: {rate_hz: 5}\n"
                                   "  watcher: {kind: monitor}\n";
  auto s = Scenario::load(dir / "s.yaml", builtin_registry());
  EXPECT_EQ(s->instance("clock1")->kind, "clock");
  EXPECT_EQ(s->instance("clock2")->kind, "clock");
  EXPECT_EQ(s->instance("watcher")->kind, "monitor");
  EXPECT_EQ(instantiate(*s, builtin_registry()).size(), 3u);
  std::filesystem::remove_all(dir);
}

TEST(Scenarios, DeploySitesSplitTheComponents) {
  const auto dir = std::filesystem::temp_directory_path() / "devre-scenario-deploy";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "s.yaml") << "name: lab\ncomponents:\n  clock: {}\n  monitor: {}\n"
                                   "deploy:\n  sites:\n    sim: {host: sim.local, components: [clock]}\n"
                                   "    console: {host: console.local, components: [monitor]}\n";
  auto s = Scenario::load(dir / "s.yaml", builtin_registry());
  ASSERT_EQ(s->sites().size(), 2u);
  EXPECT_EQ(s->site("sim")->host, "sim.local");
  EXPECT_EQ(s->site("console")->components, std::vector<std::string>{"monitor"});
  std::filesystem::remove_all(dir);
}

TEST(Scenarios, SeedStreamsDependOnSeedAndIdOnly) {
  auto s = Scenario::load(kSource / "scenarios/smoke.yaml", builtin_registry());
  const auto a = s->seed_for("compass1");
  EXPECT_EQ(a, s->seed_for("compass1"));
  EXPECT_NE(a, s->seed_for("compass2"));
}

TEST(Cli, CheckUnknownFileIsAUsageError) {
  const auto r = test::run({DEVRE_EXECUTABLE, "check", "/nonexistent.yaml"});
  EXPECT_EQ(r.exit_code, 2);
}

TEST(Cli, EverySubcommandHasHelp) {
  for (const char* sub : {"check", "run", "node", "topics", "echo"}) {
    const auto r = test::run({DEVRE_EXECUTABLE, sub, "--help"});
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.out.find("Usage:"), std::string::npos) << sub;
  }
}

}  // namespace
}  // namespace devre
