// Recording and replay end to end, with real processes on the test's own domain: lockstep round
// trips that are exact, a real-time round trip within 1 ms, a recorder killed with SIGKILL and
// recovered, SIGINT losing nothing, the start/stop command, experiment 1 re-run on a replayed
// depth sensor, an independent reader (the npm @mcap/core and omgidl packages) accepting the
// files, and damaged files refused in one line by every command.

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>

#include "devre/runtime/bus.h"
#include "devre/runtime/dds.h"
#include "devre/runtime/raw.h"
#include "devre/runtime/topics.h"
#include "eventually.h"
#include "process.h"
#include "run_files.h"
#include "devre/runtime/introspect.h"
#include "recorder/decoded.h"
#include "recorder/mcap.h"
#include "stall_witness.h"

namespace devre {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kDevre = DEVRE_EXECUTABLE;
const std::string kDepth(topics::kDepthPressure.info.name);
const std::string kThrusters(topics::kThrusterCommand.info.name);
const std::string kNavState(topics::kNavState.info.name);
const std::string kRecorderCommand(topics::kRecorderCommand.info.name);
// A reliable topic for the real-time tests: a best-effort reader drops what arrives before it
// has matched the writer, whoever records it.
const std::string kSetpoint(topics::kSetpoint.info.name);

fs::path dir() {
  static const fs::path d = [] {
    fs::path p = fs::temp_directory_path() / ("devre-recorder-test-" + std::to_string(::getpid()));
    fs::create_directories(p);
    return p;
  }();
  return d;
}

// Experiment 1 (the paper's depth steps), shortened, with a recorder; `sensors` replaces the
// depth sensor's line (a replay), `recorder` is the recorder's section.
fs::path experiment1(const std::string& name, const std::string& recorder, const std::string& depth = "{rate_hz: 10}",
                     double duration_s = 30) {
  const fs::path p = dir() / (name + ".yaml");
  std::ofstream s(p);
  s << "name: " << name << "\nseed: 2001\nmode: virtual\nduration_s: " << duration_s << "\n"
    << "vehicle: " << DEVRE_SOURCE_DIR << "/scenarios/vehicles/garbi.yaml\n"
    << "components:\n"
    << "  dynamics: {publish_rate_hz: 50}\n"
    << "  navigation: {rate_hz: 20}\n"
    << "  lowlevel: {rate_hz: 20, depth: {kp: 200, ki: 1, kd: 0}}\n"
    << "  setpoints:\n    heading_deg: 0\n    steps: [{at_s: 0, depth_m: 1}, {at_s: 10, depth_m: 3}, {at_s: 20, depth_m: 2}]\n"
    << "  recorder: " << recorder << "\n"
    << "sensors:\n  compass1: {}\n  compass2: {}\n  speed1: {}\n  speed2: {}\n  depth: " << depth << "\n  bottle: {}\n"
    << "actuators:\n  thrusters: {}\n";
  return p;
}

// The messages of `topic` (all when empty) in a recording; `tolerant`: also of one still being
// written (its chunks flushed so far).
std::uint64_t count_messages(const fs::path& file, const std::string& topic = "", bool tolerant = false) {
  std::map<std::uint16_t, std::string> names;
  std::uint64_t n = 0;
  mcap::Reader::Callbacks cb;
  cb.on_channel = [&](const mcap::Channel& c) { names[c.id] = c.topic; };
  cb.on_message = [&](const mcap::Message& m) { n += topic.empty() || names[m.channel_id] == topic; };
  mcap::Reader::Options options;
  options.strict = !tolerant;
  try {
    mcap::Reader::scan(file.string(), cb, options);
  } catch (const std::exception&) {
    if (!tolerant) throw;
  }
  return n;
}

bool one_line(const std::string& s) {
  return !s.empty() && s.back() == '\n' && s.find('\n') == s.size() - 1;
}

// The lockstep recording of experiment 1 the other tests replay (made once).
const fs::path& lockstep_recording() {
  static const fs::path file = [] {
    const fs::path out = dir() / "exp1.mcap";
    const auto scenario = experiment1("record_exp1", "{output: '" + out.string() + "'}");
    const auto r = test::run({kDevre, "run", scenario.string(), "--clock", "lockstep", "--domain", test::domain()}, 60s);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return out;
  }();
  return file;
}

TEST(Recorder, LockstepRecordingsOfTheSameScenarioAreIdentical) {
  const fs::path& a = lockstep_recording();
  const fs::path b = dir() / "exp1-again.mcap";
  const auto scenario = experiment1("record_exp1_again", "{output: '" + b.string() + "'}");
  const auto r = test::run({kDevre, "run", scenario.string(), "--clock", "lockstep", "--domain", test::domain()}, 60s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Health carries wall-clock figures (uptime, loop costs): everything else must match exactly.
  // In lockstep sim/clock carries the lockstep protocol (MATCH, STOP), whose first samples meet
  // a reader or not depending on discovery.
  const auto diff = test::run({kDevre, "diff", a.string(), b.string(), "--compare-source", "--topics",
                               "(?!system/health|sim/clock).*"});
  EXPECT_EQ(diff.exit_code, 0) << diff.out << diff.err;
  EXPECT_NE(diff.out.find("identical"), std::string::npos) << diff.out;
  EXPECT_GT(count_messages(a, kThrusters), 500u);  // 30 s at 20 Hz
}

TEST(Recorder, LockstepRecordReplayRecordIsExact) {
  const fs::path& a = lockstep_recording();
  const fs::path b = dir() / "exp1-replayed.mcap";
  const auto r = test::run({kDevre, "replay", a.string(), "--clock", "lockstep", "--record", b.string(), "--domain",
                            test::domain()}, 60s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Same payloads (but the replay mark) at exactly the same relative times (tolerance 0).
  const auto diff = test::run({kDevre, "diff", a.string(), b.string(), "--topics", "(?!sim/clock|system/.*).*"});
  EXPECT_EQ(diff.exit_code, 0) << diff.out << diff.err;
  EXPECT_EQ(count_messages(b, kNavState), count_messages(a, kNavState));
  // And the replay marked what it played: with the source compared, every topic differs.
  const auto strict = test::run({kDevre, "diff", a.string(), b.string(), "--topics", kDepth, "--compare-source"});
  EXPECT_EQ(strict.exit_code, 1) << strict.out;
  EXPECT_NE(strict.out.find("\"SOURCE_VIRTUAL\" vs \"SOURCE_REPLAY\""), std::string::npos) << strict.out;
}

TEST(Recorder, ExperimentOneRunsOnAReplayedDepthSensor) {
  const fs::path& a = lockstep_recording();
  const fs::path c = dir() / "exp1-on-replay.mcap";
  const auto scenario =
      experiment1("replay_depth", "{output: '" + c.string() + "'}", "{source: replay, file: '" + a.string() + "'}");
  const auto r = test::run({kDevre, "run", scenario.string(), "--clock", "lockstep", "--domain", test::domain()}, 60s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The depth samples came from the recording; navigation and the low level ran on them and
  // commanded the thrusters exactly as in the recorded run.
  const auto diff = test::run({kDevre, "diff", a.string(), c.string(), "--topics", kDepth + "|" + kNavState + "|" + kThrusters});
  EXPECT_EQ(diff.exit_code, 0) << diff.out << diff.err;
  const auto exported = test::run({kDevre, "export", c.string(), "--topic", kDepth, "--json"});
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  std::istringstream lines(exported.out);
  std::string line;
  std::size_t n = 0;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j["message"]["header"]["source"], "SOURCE_REPLAY");
    ++n;
  }
  EXPECT_EQ(n, count_messages(a, kDepth));
  // A control change shows: a different depth gain gives different thruster commands.
  const fs::path d = dir() / "exp1-changed.mcap";
  auto changed = experiment1("replay_depth_changed", "{output: '" + d.string() + "'}",
                             "{source: replay, file: '" + a.string() + "'}");
  {
    std::string text = test::read_file(changed);
    text = std::regex_replace(text, std::regex("kp: 200"), "kp: 150");
    std::ofstream(changed) << text;
  }
  ASSERT_EQ(test::run({kDevre, "run", changed.string(), "--clock", "lockstep", "--domain", test::domain()}, 60s).exit_code, 0);
  const auto differs = test::run({kDevre, "diff", a.string(), d.string(), "--topics", kThrusters});
  EXPECT_EQ(differs.exit_code, 1) << differs.out;
  EXPECT_NE(differs.out.find("DIFFERS  " + kThrusters), std::string::npos) << differs.out;
}

TEST(Recorder, ReplayPlaysAPartOnOtherTopicsAndRefusesAWrongRemap) {
  const fs::path& a = lockstep_recording();
  const std::string calibration(topics::kNavCalibration.info.name);
  const std::string hmi_calibration(topics::kCalibrationCommand.info.name);
  const fs::path part = dir() / "part.mcap";
  const auto r = test::run({kDevre, "replay", a.string(), "--clock", "lockstep", "--topics", kDepth + "|" + calibration,
                            "--remap", calibration + ":" + hmi_calibration, "--end", "12", "--record", part.string(),
                            "--domain", test::domain()}, 60s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The first 12 s of depth samples (log times from 0: the sensor's 10 Hz ticks 0.1 ... 12.0 s)
  // and the calibration, now on hmi/calibration.
  std::uint64_t expected = 0;
  std::map<std::uint16_t, std::string> names;
  mcap::Reader::Callbacks cb;
  cb.on_channel = [&](const mcap::Channel& c) { names[c.id] = c.topic; };
  cb.on_message = [&](const mcap::Message& m) { expected += names[m.channel_id] == kDepth && m.log_time_ns <= 12'000'000'000ULL; };
  mcap::Reader::scan(a.string(), cb);
  EXPECT_EQ(count_messages(part, kDepth), expected);
  EXPECT_GT(expected, 100u);
  EXPECT_EQ(count_messages(part, hmi_calibration), 1u);
  EXPECT_EQ(count_messages(part, calibration), 0u);
  // A topic of another type is refused before anything is published.
  const auto bad = test::run({kDevre, "replay", a.string(), "--topics", kDepth, "--remap", kDepth + ":" + kNavState,
                              "--domain", test::domain()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_TRUE(one_line(bad.err)) << bad.err;
  EXPECT_NE(bad.err.find("devre::nav::NavState"), std::string::npos) << bad.err;
}

// A recording made with an older contract (here: before header.origin_ns) replays: each sample
// is decoded with the file's own schema and encoded again with this build's, absent fields zero,
// and says so; typed readers then take it like any other.
TEST(Recorder, ARecordingOfAnOlderContractIsEncodedAgainOnReplay) {
  const introspect::Type* now = introspect::TypeLibrary::embedded().find(topics::kDepthPressure.info.type_name);
  ASSERT_NE(now, nullptr);
  std::string old_idl;
  std::istringstream lines(introspect::to_idl(*now));
  for (std::string line; std::getline(lines, line);) {
    if (line.find("origin_ns") == std::string::npos) old_idl += line + "\n";
  }
  ASSERT_LT(old_idl.size(), introspect::to_idl(*now).size()) << "the header no longer has origin_ns to leave out";
  introspect::TypeLibrary old;
  old.parse(old_idl, "old.idl");
  const introspect::Type* then = old.find(topics::kDepthPressure.info.type_name);
  ASSERT_NE(then, nullptr);
  const fs::path file = dir() / "older-contract.mcap";
  {
    mcap::Writer w(file.string(), {});
    const auto schema = w.add_schema(std::string(topics::kDepthPressure.info.type_name), "omgidl",
                                     std::vector<std::uint8_t>(old_idl.begin(), old_idl.end()));
    const auto channel = w.add_channel(schema, kDepth, "cdr", {});
    for (int i = 1; i <= 20; ++i) {
      nlohmann::ordered_json j;
      j["header"] = {{"stamp_ns", i * 100'000'000LL}, {"seq", i}, {"source", "SOURCE_VIRTUAL"}, {"source_id", "depth"}};
      j["pressure_bar"] = 1.0 + 0.01 * i;
      const auto bytes = introspect::encode(*then, j);
      mcap::Message m{channel, static_cast<std::uint32_t>(i), static_cast<std::uint64_t>(i) * 100'000'000ULL,
                      static_cast<std::uint64_t>(i) * 100'000'000ULL, bytes.data(), bytes.size()};
      w.write(m);
    }
    w.close();
  }
  const fs::path again = dir() / "older-contract-replayed.mcap";
  const auto r = test::run({kDevre, "replay", file.string(), "--clock", "lockstep", "--record", again.string(), "--domain",
                            test::domain()}, 60s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(kDepth + ": 20 samples recorded with an older contract, encoded again"), std::string::npos) << r.err;
  // The new recording holds them in this build's contract, values kept, origin not known (0).
  std::vector<double> pressures;
  mcap::Decoders d(again.string());
  mcap::Reader::scan(again.string(), mcap::callbacks(d, [&](const mcap::Message& m) {
    if (d.channel_of(m.channel_id).topic != kDepth) return;
    const auto j = d.decode(m);
    EXPECT_EQ(j["header"]["origin_ns"], 0);
    pressures.push_back(j["pressure_bar"].get<double>());
  }));
  ASSERT_EQ(pressures.size(), 20u);
  for (int i = 1; i <= 20; ++i) EXPECT_DOUBLE_EQ(pressures[static_cast<std::size_t>(i - 1)], 1.0 + 0.01 * i);
}

TEST(Recorder, PlotDrawsAFieldAndNamesAMissingOne) {
  const fs::path& a = lockstep_recording();
  const fs::path png = dir() / "depth.png";
  const auto r = test::run({kDevre, "plot", a.string(), "--topic", kNavState, "--field", "depth_m", "--invert", "-o", png.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(png, std::ios::binary);
  std::vector<unsigned char> head(24);
  in.read(reinterpret_cast<char*>(head.data()), 24);
  ASSERT_EQ(head[1], 'P');
  ASSERT_EQ(head[2], 'N');
  const unsigned width = head[16] << 24 | head[17] << 16 | head[18] << 8 | head[19];
  EXPECT_EQ(width, 1200u);
  const auto missing = test::run({kDevre, "plot", a.string(), "--topic", kNavState, "--field", "no_such_field", "-o", png.string()});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_TRUE(one_line(missing.err)) << missing.err;
  EXPECT_NE(missing.err.find("no_such_field"), std::string::npos);
}

TEST(Recorder, AnIndependentReaderAcceptsEveryFileAndDecodesEveryMessage) {
  const fs::path& a = lockstep_recording();
  const std::string check = std::string(DEVRE_SOURCE_DIR) + "/tests/mcap_js/check.mjs";
  ASSERT_TRUE(fs::exists(std::string(DEVRE_SOURCE_DIR) + "/tests/mcap_js/node_modules/@mcap/core"))
      << "run `npm ci` in tests/mcap_js (deploy/setup.sh does)";
  std::vector<fs::path> files{a};
  for (const std::string c : {"lz4", "none"}) {
    const fs::path f = dir() / ("exp1-" + c + ".mcap");
    const auto scenario = experiment1("record_" + c, "{output: '" + f.string() + "', compression: " + c + ", chunk_kb: 64}",
                                      "{rate_hz: 10}", 10);
    ASSERT_EQ(test::run({kDevre, "run", scenario.string(), "--clock", "lockstep", "--domain", test::domain()}, 60s).exit_code, 0);
    files.push_back(f);
  }
  for (const auto& f : files) {
    const std::uint64_t n = count_messages(f);
    const auto r = test::run({DEVRE_NODE, check, f.string(), "--expect-messages", std::to_string(n)}, 60s);
    EXPECT_EQ(r.exit_code, 0) << f << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j["ok"].get<bool>());
    EXPECT_EQ(j["decoded"].get<std::uint64_t>(), n);
    EXPECT_GE(j["schemas"].get<int>(), 10);
  }
  // And it refuses a damaged one.
  auto bytes = [&] {
    std::ifstream in(a, std::ios::binary);
    return std::vector<char>((std::istreambuf_iterator<char>(in)), {});
  }();
  bytes[bytes.size() / 2] ^= 0x20;
  const fs::path bad = dir() / "js-bad.mcap";
  std::ofstream(bad, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  EXPECT_EQ(test::run({DEVRE_NODE, check, bad.string()}, 60s).exit_code, 1);
}

// Log times of a file's messages, in the file's order [ns, system clock].
std::vector<std::int64_t> log_times(const fs::path& file) {
  std::vector<std::int64_t> t;
  mcap::Reader::Callbacks cb;
  cb.on_message = [&](const mcap::Message& m) { t.push_back(static_cast<std::int64_t>(m.log_time_ns)); };
  mcap::Reader::scan(file.string(), cb);
  return t;
}

TEST(Recorder, RealTimeRecordReplayRecordKeepsPayloadsAndTimingWithinAMillisecond) {
  const fs::path a = dir() / "rt-a.mcap";
  const fs::path b = dir() / "rt-b.mcap";
  {
    test::Process rec({kDevre, "record", "-o", a.string(), "--topics", kSetpoint, "--domain", test::domain()});
    // pub waits for its reader (the recorder) before the first sample.
    const auto pub = test::run({kDevre, "pub", kSetpoint, R"({"depth_m": 2.5, "depth_active": true})", "--rate", "200",
                                "-n", "1000", "--domain", test::domain()}, 30s);
    ASSERT_EQ(pub.exit_code, 0) << pub.err;
    rec.signal(SIGINT);  // pub has its acknowledgements: every sample is in the recorder's inbox
    ASSERT_TRUE(rec.wait(10s));
    ASSERT_EQ(rec.exit_code(), 0) << rec.err();
  }
  ASSERT_EQ(count_messages(a, kSetpoint), 1000u) << "SIGINT lost nothing";
  // The machine's own stalls during the replay, seen by a witness above both processes.
  std::unique_ptr<test::StallWitness> witness;
  {
    // Real-time priority where the machine grants it (root: CI): the timing below is to a tenth of
    // a millisecond, and another process's burst must not decide it.
    test::Process rec({kDevre, "record", "-o", b.string(), "--topics", kSetpoint, "--priority", "20", "--domain",
                       test::domain()});
    witness = std::make_unique<test::StallWitness>();
    const auto replay = test::run({kDevre, "replay", a.string(), "--wait", "10", "--priority", "10", "--domain",
                                   test::domain()}, 30s);
    witness->stop();
    ASSERT_EQ(replay.exit_code, 0) << replay.err;
    rec.signal(SIGINT);
    ASSERT_TRUE(rec.wait(10s));
  }
  ASSERT_EQ(count_messages(b, kSetpoint), 1000u);
  // Identical payloads (the stamps moved with the replay's start; their timing is judged below,
  // not here, so a stall of the machine does not count as a payload difference)...
  const auto diff = test::run({kDevre, "diff", a.string(), b.string(), "--time-tolerance", "1"});
  EXPECT_EQ(diff.exit_code, 0) << diff.out;
  // ...and each sample where it belongs, relative to the first file: the offset of the whole
  // replay (the median) is not an error, and one slow first sample must not shift the rest.
  // Judged where the machine gave its cores. On this shared virtual machine a whole core goes
  // now and then for 2-16 ms, in a bad run for a quarter of it (CI: 74% within 1 ms, a median
  // of 0.22 ms); the witness sees those stalls, so a sample late across one is excused and
  // counted, and the path's precision is judged on the rest: at least 95% within 1 ms (typically
  // 99.9%), a median within 0.2 ms of the witness's own median lateness.
  const auto ta = log_times(a);
  const auto tb = log_times(b);
  ASSERT_EQ(ta.size(), tb.size());
  std::vector<std::int64_t> offset;
  for (std::size_t i = 0; i < ta.size(); ++i) offset.push_back((tb[i] - tb[0]) - (ta[i] - ta[0]));
  std::vector<std::int64_t> sorted = offset;
  std::sort(sorted.begin(), sorted.end());
  const std::int64_t median_offset = sorted[sorted.size() / 2];
  std::vector<double> err;
  std::size_t excused = 0;
  for (std::size_t i = 0; i < offset.size(); ++i) {
    const std::int64_t e = offset[i] - median_offset;  // > 0: late
    if (witness->stalled(tb[i] - std::max<std::int64_t>(e, 0), tb[i], 500'000)) {
      ++excused;
      continue;
    }
    err.push_back(std::fabs(static_cast<double>(e)) * 1e-6);
  }
  std::sort(err.begin(), err.end());
  const double witness_p50_ms = witness->lateness_quantile(0.5) * 1e-6;
  std::cout << "the machine: " << witness->stalls().size() << " stalls of a core over 0.5 ms during the replay (witness "
            << (witness->realtime() ? "at SCHED_FIFO 90" : "at normal priority") << ", median lateness "
            << witness_p50_ms << " ms); " << excused << " of " << offset.size() << " samples late across one\n";
  if (err.size() < offset.size() / 2) {
    GTEST_SKIP() << "the machine stalled through more than half of the replay (" << excused << " of " << offset.size()
                 << " samples): no real-time figure can be judged on it";
  }
  const double p50 = err[err.size() / 2], p95 = err[err.size() * 95 / 100], p99 = err[err.size() * 99 / 100];
  std::cout << "replay timing error of the other " << err.size() << " [ms]: median " << p50 << ", p95 " << p95
            << ", p99 " << p99 << ", max " << err.back() << '\n';
  const auto within = static_cast<double>(std::count_if(err.begin(), err.end(), [](double e) { return e <= 1.0; }));
  std::cout << "within 1 ms: " << 100.0 * within / static_cast<double>(err.size()) << "%\n";
  EXPECT_LE(p50, 0.2 + witness_p50_ms);
  EXPECT_GE(within / static_cast<double>(err.size()), 0.95);
}

TEST(Recorder, AKilledRecorderLeavesWhatItFlushedAndRecoverMakesItWhole) {
  const fs::path k = dir() / "killed.mcap";
  test::Process rec({kDevre, "record", "-o", k.string(), "--topics", kSetpoint, "--domain", test::domain()});
  test::Process pub({kDevre, "pub", kSetpoint, R"({"depth_m": 1.5})", "--rate", "200", "--duration", "6", "--domain",
                     test::domain()});
  // Once the file holds two flushed chunks (one a second), kill the recorder where it stands.
  ASSERT_TRUE(test::eventually([&] { return fs::exists(k) && fs::file_size(k) > 4000; }, 10s));
  const auto first = fs::file_size(k);
  ASSERT_TRUE(test::eventually([&] { return fs::file_size(k) > first; }, 10s)) << "no second chunk";
  const auto killed_at = std::chrono::system_clock::now();
  rec.signal(SIGKILL);
  ASSERT_TRUE(rec.wait(5s));
  pub.signal(SIGINT);
  pub.wait(5s);
  const auto info = test::run({kDevre, "info", k.string()});
  EXPECT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("INCOMPLETE"), std::string::npos) << info.out;
  const fs::path r = dir() / "killed.recovered.mcap";
  const auto rc = test::run({kDevre, "recover", k.string()});
  ASSERT_EQ(rc.exit_code, 0) << rc.err;
  EXPECT_TRUE(fs::exists(r));
  const auto info2 = test::run({kDevre, "info", r.string()});
  EXPECT_NE(info2.out.find("complete (summary"), std::string::npos) << info2.out;
  // Every message of the chunks closed before the kill, none missing in between: the sequence
  // numbers run 1, 2, 3... and the last one was stamped less than 1.5 s before the kill (chunks
  // are flushed every second).
  std::vector<std::uint64_t> seqs;
  std::int64_t last_stamp = 0;
  mcap::Reader::Callbacks cb;
  cb.on_message = [&](const mcap::Message& m) {
    RawHeader h;
    h.parse(std::vector<std::uint8_t>(m.data, m.data + m.size));
    seqs.push_back(h.seq());
    last_stamp = h.stamp_ns();
  };
  mcap::Reader::scan(r.string(), cb);
  ASSERT_GT(seqs.size(), 100u);
  for (std::size_t i = 0; i < seqs.size(); ++i) ASSERT_EQ(seqs[i], i + 1) << "message " << i;
  const std::int64_t kill_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(killed_at.time_since_epoch()).count();
  EXPECT_LT(static_cast<double>(kill_ns - last_stamp) * 1e-9, 1.5);
  // The tolerant read of the original gives the same messages.
  mcap::Reader::Options tolerant;
  tolerant.strict = false;
  EXPECT_EQ(mcap::Reader::scan(k.string(), {}, tolerant).messages, seqs.size());
}

TEST(Recorder, ATopicOutsideTheContractIsRecordedWithoutASchema) {
  const fs::path f = dir() / "foreign.mcap";
  test::Process rec({kDevre, "record", "-o", f.string(), "--domain", test::domain()});
  // Another program's topic: a raw writer on a name and type the contract does not know.
  const TopicInfo custom{"lab/custom_probe", "lab::Probe", qos::kSensor, ""};
  Participant p(std::stoi(test::domain()), "foreign-writer");
  auto* w = p.raw_writer(custom);

  // Matched on both sides: the recorder says it records the topic once its reader exists (and a
  // reader created after its participant discovered the writer matches it at once), and the
  // writer has seen that reader.
  ASSERT_TRUE(test::eventually([&] {
    eprosima::fastdds::dds::PublicationMatchedStatus st;
    w->get_publication_matched_status(st);
    return st.current_count > 0 && rec.err().find("also recording lab/custom_probe") != std::string::npos;
  }, 10s)) << rec.err();
  for (int i = 1; i <= 30; ++i) {
    RawSample s;
    s.bytes = {0, 1, 0, 0};
    s.bytes.resize(40, static_cast<std::uint8_t>(i));
    ASSERT_TRUE(w->write(&s)) << "sample " << i;
  }
  // All 30 in the file's flushed chunks (a chunk a second) before the recorder is stopped.
  EXPECT_TRUE(test::eventually([&] { return count_messages(f, "lab/custom_probe", true) == 30; }, 10s));
  rec.signal(SIGINT);
  ASSERT_TRUE(rec.wait(10s));
  EXPECT_EQ(count_messages(f, "lab/custom_probe"), 30u) << rec.err();
  const auto info = test::run({kDevre, "info", f.string(), "--json"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto j = nlohmann::json::parse(info.out);
  ASSERT_TRUE(j["topics"].contains("lab/custom_probe")) << info.out;
  EXPECT_EQ(j["topics"]["lab/custom_probe"]["messages"], 30);
  EXPECT_EQ(j["topics"]["lab/custom_probe"]["type"], "");  // no schema
  const auto replay = test::run({kDevre, "replay", f.string(), "--wait", "0", "--domain", test::domain()});
  EXPECT_NE(replay.err.find("skipping lab/custom_probe"), std::string::npos) << replay.err;
}

TEST(Recorder, AFleetsVehicleTopicIsRecordedWithItsSchema) {
  // `devre record` outside a scenario knows the declared topics only; a fleet's vehicle's (the
  // declared name under the vehicle's) it learns from discovery and records as those.
  const fs::path f = dir() / "vehicle.mcap";
  test::Process rec({kDevre, "record", "-o", f.string(), "--topics", ".*nav/state", "--domain", test::domain()});
  const auto alpha_nav = topics::of_vehicle(topics::kNavState, "alpha");
  const std::string name(alpha_nav.info.name);
  Participant p(std::stoi(test::domain()), "alpha-navigation");
  auto w = p.writer(alpha_nav, {common::SOURCE_VIRTUAL, "alpha/navigation"});
  ASSERT_TRUE(test::eventually([&] {
    return w.matched() > 0 && rec.err().find("also recording " + name + " (vehicle alpha)") != std::string::npos;
  }, 10s)) << rec.err();
  for (int i = 1; i <= 20; ++i) {
    nav::NavState s;
    s.depth_m(0.5 * i);
    ASSERT_TRUE(w.write_stamped(s, i * 100'000'000LL)) << "sample " << i;
  }
  EXPECT_TRUE(test::eventually([&] { return count_messages(f, name, true) == 20; }, 10s));
  rec.signal(SIGINT);
  ASSERT_TRUE(rec.wait(10s));
  const auto info = test::run({kDevre, "info", f.string(), "--json"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto j = nlohmann::json::parse(info.out);
  ASSERT_TRUE(j["topics"].contains(name)) << info.out;
  EXPECT_EQ(j["topics"][name]["messages"], 20);
  EXPECT_EQ(j["topics"][name]["type"], std::string(topics::kNavState.info.type_name));  // the declared topic's schema
  // Decoded with it: the depths written, in order.
  const auto exported = test::run({kDevre, "export", f.string(), "--topic", name, "--json"});
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  std::istringstream lines(exported.out);
  std::vector<double> depths;
  for (std::string line; std::getline(lines, line);) depths.push_back(nlohmann::json::parse(line)["message"]["depth_m"]);
  ASSERT_EQ(depths.size(), 20u) << exported.out;
  for (std::size_t i = 0; i < depths.size(); ++i) EXPECT_DOUBLE_EQ(depths[i], 0.5 * static_cast<double>(i + 1));
}

TEST(Recorder, TheRecorderComponentStartsAndStopsOnCommand) {
  const fs::path scenario = dir() / "recorder_cmd.yaml";
  const fs::path out = dir() / "commanded.mcap";
  std::ofstream(scenario) << "name: recorder_cmd\ncomponents:\n  recorder: {record: false, topics: '" << kSetpoint << "'}\n";
  test::Process run({kDevre, "run", scenario.string(), "--domain", test::domain()});
  const std::string start = R"({"record": true, "path": ")" + out.string() + R"("})";
  ASSERT_EQ(test::run({kDevre, "pub", kRecorderCommand, start, "--domain", test::domain()}).exit_code, 0);
  ASSERT_TRUE(test::eventually([&] { return fs::exists(out); }, 10s)) << run.err();
  // pub returns once the recorder has acknowledged every sample (a reliable topic): the stop
  // that follows finds them all in the recorder's inbox and writes them before closing.
  ASSERT_EQ(test::run({kDevre, "pub", kSetpoint, R"({"depth_m": 1.1})", "--rate", "100", "-n", "50", "--domain",
                       test::domain()}, 30s).exit_code, 0);
  ASSERT_EQ(test::run({kDevre, "pub", kRecorderCommand, R"({"record": false})", "--domain", test::domain()}).exit_code, 0);
  // Until the recorder has taken the stop, the file is still being written: its bytes may not
  // even have reached the disk yet (a scan then finds no magic and throws), or it has no footer.
  mcap::FileInfo info;
  std::string why;
  ASSERT_TRUE(test::eventually([&] {
    mcap::Reader::Options o;
    o.strict = false;
    try {
      info = mcap::Reader::scan(out.string(), {}, o);
    } catch (const mcap::McapError& e) {
      why = e.what();
      return false;
    }
    why = info.incomplete_why;
    return info.complete;
  }, 10s)) << why;
  EXPECT_EQ(count_messages(out, kSetpoint), 50u);
  run.signal(SIGINT);
  EXPECT_TRUE(run.wait(10s));
}

TEST(Recorder, DamagedFilesGetOneLineErrorsFromEveryCommand) {
  const fs::path& good = lockstep_recording();
  std::ifstream in(good, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
  auto make = [&](const std::string& name, std::vector<char> b) {
    const fs::path p = dir() / name;
    std::ofstream(p, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
    return p;
  };
  std::vector<fs::path> bad;
  bad.push_back(make("truncated.mcap", std::vector<char>(bytes.begin(), bytes.begin() + static_cast<long>(bytes.size() / 2))));
  auto flipped = bytes;
  flipped[bytes.size() / 3] ^= 0x01;
  bad.push_back(make("corrupt.mcap", flipped));
  auto magic = bytes;
  magic[0] = 'X';
  bad.push_back(make("magic.mcap", magic));
  auto absurd = bytes;
  for (int i = 0; i < 8; ++i) absurd[9 + i] = static_cast<char>(0x7F);
  bad.push_back(make("absurd.mcap", absurd));
  bad.push_back(make("empty.mcap", {}));
  {
    // A schema that does not parse, on a real topic with a real payload.
    const fs::path p = dir() / "bad-schema.mcap";
    mcap::Writer w(p.string(), {});
    const std::string idl = "module devre { struct Pressure { double x";
    const auto s = w.add_schema("devre::sensors::Pressure", "omgidl", std::vector<std::uint8_t>(idl.begin(), idl.end()));
    const auto c = w.add_channel(s, kDepth, "cdr", {});
    std::vector<std::uint8_t> payload(40, 0);
    payload[1] = 1;
    mcap::Message m{c, 1, 5, 5, payload.data(), payload.size()};
    w.write(m);
    w.close();
    bad.push_back(p);
  }
  const std::string png = (dir() / "bad.png").string();
  for (const auto& f : bad) {
    SCOPED_TRACE(f.filename().string());
    const std::vector<std::vector<std::string>> commands{
        {kDevre, "info", f.string()},
        {kDevre, "export", f.string(), "--topic", kDepth},
        {kDevre, "plot", f.string(), "--topic", kDepth, "--field", "pressure_bar", "-o", png},
        {kDevre, "diff", good.string(), f.string()},
        {kDevre, "recover", f.string(), "-o", (dir() / "bad-recovered.mcap").string()},
        {kDevre, "replay", f.string(), "--wait", "0", "--domain", test::domain()},
    };
    for (const auto& cmd : commands) {
      const auto r = test::run(cmd, 30s);
      EXPECT_LT(r.exit_code, 128) << cmd[1] << " crashed: " << r.err;
      if (r.exit_code != 0) {
        EXPECT_TRUE(one_line(r.err)) << cmd[1] << ": '" << r.err << "'";
      }
      const bool readable_anyway = cmd[1] == "info" || cmd[1] == "recover" || cmd[1] == "replay";
      if (f.filename() == "bad-schema.mcap") {
        if (cmd[1] == "export" || cmd[1] == "plot" || cmd[1] == "diff") {
          EXPECT_NE(r.exit_code, 0) << cmd[1];
          EXPECT_NE(r.err.find("schema devre::sensors::Pressure"), std::string::npos) << r.err;
        }
      } else if (!readable_anyway) {
        EXPECT_NE(r.exit_code, 0) << cmd[1] << " accepted a damaged file";
      }
    }
  }
}

}  // namespace
}  // namespace devre
