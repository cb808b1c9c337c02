// DDS-Security (docs/SECURITY.md), with a real keystore and real processes on the test's domain:
//
// - the keystore tool: permissions drawn from each component's ports, signatures checked, a
//   tampered document and a revoked identity found by `devre security check`;
// - experiment 1 secured in lockstep: the same depth.csv, byte for byte, as without security;
// - a participant without a certificate receives nothing, and the thruster command it writes
//   moves nothing; an identity with the permission does move them (the control);
// - an identity without write permission on actuators/thrusters is refused, and says so;
// - a revoked identity is refused, by its own process and, with a stale copy of the keystore, by
//   the running components, which report the refusal in system/health;
// - a capture of the loopback traffic of a secured run holds neither a published sentinel nor a
//   topic name, while the same capture of a plain run holds both (the capture's own control).

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "devre/runtime/topics.h"
#include "security/keystore.h"
#include "eventually.h"
#include "process.h"

namespace devre {
namespace {

namespace fs = std::filesystem;
using test::Process;

const std::string kDevre = DEVRE_EXECUTABLE;
const std::string kThrusters(topics::kThrusterCommand.info.name);
const std::string kApplied(topics::kSimThrusters.info.name);
template <typename Topic>
std::string name(const Topic& t) {
  return std::string(t.info.name);
}
const std::string kSource = DEVRE_SOURCE_DIR;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

test::Result devre(std::vector<std::string> args, std::chrono::seconds timeout = std::chrono::seconds(60),
                   std::vector<std::string> env = {}) {
  args.insert(args.begin(), kDevre);
  return test::run(args, timeout, std::move(env));
}

// Every test's keystore: virtual_depth's and thruster_test's components and the tools; `stale` is
// a copy taken before `operator` was revoked in `keys`.
class Security : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::remove_all(root());
    fs::create_directories(root());
    auto r = devre({"security", "init", keys().string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const char* s : {"scenarios/virtual_depth.yaml", "scenarios/thruster_test.yaml", "tests/data/scenarios/fleet_pair.yaml"}) {
      r = devre({"security", "add", keys().string(), "--scenario", kSource + "/" + s});
      ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    fs::copy(keys(), stale(), fs::copy_options::recursive);
    r = devre({"security", "revoke", keys().string(), "operator"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static fs::path root() { return fs::current_path() / "security_work"; }
  static fs::path keys() { return root() / "keys"; }
  static fs::path stale() { return root() / "stale"; }
};

TEST_F(Security, PermissionsAreTheComponentsPorts) {
  // navigation writes its estimate, its calibration and its heartbeat, and nothing else.
  const std::string nav = slurp(keys() / "identities/navigation/permissions.xml");
  const std::regex publish("<publish>([\\s\\S]*?)</publish>"), topic("<topic>([^<]*)</topic>");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(nav, m, publish)) << nav;
  std::vector<std::string> written;
  const std::string block = m[1];
  for (std::sregex_iterator it(block.begin(), block.end(), topic), end; it != end; ++it) written.push_back((*it)[1]);
  EXPECT_EQ(written, (std::vector<std::string>{name(topics::kNavState), name(topics::kNavCalibration),
                                               name(topics::kHealth)}));
  EXPECT_NE(nav.find("<subject_name>CN=navigation</subject_name>"), std::string::npos);
  // The observer writes nothing; the operator writes the operator's commands, not the propellers.
  EXPECT_EQ(slurp(keys() / "identities/observer/permissions.xml").find("<publish>"), std::string::npos);
  const std::string op = slurp(keys() / "identities/operator/permissions.xml");
  EXPECT_NE(op.find("<topic>system/sources</topic>"), std::string::npos);
  EXPECT_EQ(op.find("<topic>actuators/thrusters</topic>"), std::string::npos);
}

// A fleet (tests/data/scenarios/fleet_pair.yaml): alpha's propellers are the identity
// alpha.thrusters, which writes alpha's applied speeds and never bravo's, and reads every
// vehicle's; secured, the fleet runs in lockstep with nothing refused.
TEST_F(Security, AFleetsComponentWritesItsVehiclesTopicsOnly) {
  const std::string perms = slurp(keys() / "identities/alpha.thrusters/permissions.xml");
  ASSERT_FALSE(perms.empty()) << "no identity alpha.thrusters";
  const std::regex publish("<publish>([\\s\\S]*?)</publish>"), subscribe("<subscribe>([\\s\\S]*?)</subscribe>");
  std::smatch w, r;
  ASSERT_TRUE(std::regex_search(perms, w, publish)) << perms;
  ASSERT_TRUE(std::regex_search(perms, r, subscribe)) << perms;
  const std::string writes = w[1], reads = r[1];
  EXPECT_NE(writes.find("<topic>alpha/" + kApplied + "</topic>"), std::string::npos) << writes;
  EXPECT_EQ(writes.find("bravo/"), std::string::npos) << writes;
  EXPECT_EQ(writes.find("<topic>" + kApplied + "</topic>"), std::string::npos) << "not the topic as declared: " << writes;
  EXPECT_NE(reads.find("<topic>alpha/" + kThrusters + "</topic>"), std::string::npos) << reads;
  EXPECT_NE(perms.find("<subject_name>CN=alpha.thrusters</subject_name>"), std::string::npos);
  const auto run = devre({"run", kSource + "/tests/data/scenarios/fleet_pair.yaml", "--keystore", keys().string(), "--clock",
                          "lockstep", "--duration", "2", "--domain", test::domain()},
                         std::chrono::seconds(120));
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err.find("refused"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("lockstep: duration reached"), std::string::npos) << run.err;
}

TEST_F(Security, CheckFindsTamperingAndRevocation) {
  auto r = devre({"security", "check", keys().string(), "--scenario", kSource + "/scenarios/virtual_depth.yaml"});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("ok    governance: signed by the permissions CA"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ok    lowlevel (component (a lowlevel)): covered"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("operator: revoked"), std::string::npos) << r.out;
  // A copy whose lowlevel may suddenly write the sonar: its signature no longer holds.
  const fs::path tampered = root() / "tampered";
  fs::remove_all(tampered);
  fs::copy(keys(), tampered, fs::copy_options::recursive);
  const fs::path doc = tampered / "identities/lowlevel/permissions.p7s";
  std::string text = slurp(doc);
  const std::string mine = "<topic>actuators/thrusters</topic>";
  ASSERT_NE(text.find(mine), std::string::npos);
  text.replace(text.find(mine), mine.size(), "<topic>sensors/sonar</topic>");
  std::ofstream(doc, std::ios::binary | std::ios::trunc) << text;
  r = devre({"security", "check", tampered.string()});
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("FAIL  lowlevel:"), std::string::npos) << r.out;
  // A scenario component without an identity is named.
  r = devre({"security", "check", keys().string(), "--scenario", kSource + "/scenarios/virtual_dock.yaml"});
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("no identity"), std::string::npos) << r.out;
  // Bad input: not a keystore.
  r = devre({"security", "check", (root() / "nothing").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is not a keystore"), std::string::npos) << r.err;
}

// One lockstep run of experiment 1; its depth.csv. `said`: what its log must say.
std::string experiment1(const std::vector<std::string>& extra, const std::string& said) {
  const fs::path out = fs::current_path() / "out/virtual_depth";
  fs::remove_all(out);
  std::vector<std::string> args{"run", kSource + "/scenarios/virtual_depth.yaml", "--domain", test::domain(),
                                "--clock", "lockstep"};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = devre(args, std::chrono::seconds(120));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(said), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("devre: security:"), std::string::npos) << "nothing refused: " << r.err;
  return slurp(out / "depth.csv");
}

TEST_F(Security, ExperimentOneSecuredIsByteIdenticalToPlain) {
  const std::string plain = experiment1({"--security", "off"}, "starting");
  ASSERT_GT(plain.size(), 20000u);
  const std::string secured = experiment1({"--keystore", keys().string()}, "security: enforced with keystore");
  EXPECT_EQ(secured, plain);
  // The other governance: the commands and safety topics encrypted, the others signed.
  const fs::path signed_keys = root() / "signed";
  fs::remove_all(signed_keys);
  auto r = devre({"security", "init", signed_keys.string(), "--protect", "sign"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = devre({"security", "add", signed_keys.string(), "--scenario", kSource + "/scenarios/virtual_depth.yaml"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string governance = slurp(signed_keys / "public/governance.xml");
  auto rule_of = [&](const std::string& topic) {
    const auto at = governance.find("<topic_expression>" + topic + "</topic_expression>");
    if (at == std::string::npos) return std::string("none");
    const auto meta = governance.find("<metadata_protection_kind>", at), data = governance.find("<data_protection_kind>", at);
    auto value = [&](std::size_t from) {
      const auto open = governance.find('>', from) + 1;
      return governance.substr(open, governance.find('<', open) - open);
    };
    return value(meta) + "/" + value(data);
  };
  EXPECT_EQ(rule_of(kThrusters), "ENCRYPT/ENCRYPT");
  EXPECT_EQ(rule_of(name(topics::kSafetyStatus)), "ENCRYPT/ENCRYPT");
  EXPECT_EQ(rule_of("*"), "SIGN/NONE");
  EXPECT_LT(governance.find(kThrusters), governance.find("<topic_expression>*<")) << "the first rule that matches is a topic's";
  EXPECT_EQ(devre({"security", "check", signed_keys.string()}).exit_code, 0);
  EXPECT_EQ(experiment1({"--keystore", signed_keys.string()}, "security: enforced with keystore"), plain);
}

// thruster_test running secured in real time on the test's domain.
class SecuredRun {
 public:
  explicit SecuredRun(std::vector<std::string> env = {})
      : run_({kDevre, "run", kSource + "/scenarios/thruster_test.yaml", "--domain", test::domain(), "--keystore",
              Security_keys(), "--duration", "90"},
             std::move(env)) {}
  ~SecuredRun() {
    run_.signal(SIGINT);
    run_.wait(std::chrono::seconds(20));
  }
  Process& process() { return run_; }
  static std::string Security_keys() { return (fs::current_path() / "security_work/keys").string(); }

 private:
  Process run_;
};

std::vector<std::string> on_domain(std::vector<std::string> args) {
  args.insert(args.end(), {"--domain", test::domain()});
  return args;
}

// The propellers' speeds of `count` sim/thrusters samples, read as `identity` with `keystore`.
std::vector<std::string> applied(const std::string& keystore, int count) {
  const auto r = devre(on_domain({"echo", kApplied, "--json", "-n", std::to_string(count), "--timeout", "40",
                                  "--keystore", keystore}),
                       std::chrono::seconds(60));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> out;
  const std::regex omega("\"omega_radps\":\\[([^\\]]*)\\]");
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (std::regex_search(line, m, omega)) out.push_back(m[1]);
  }
  return out;
}

bool all_still(const std::vector<std::string>& omegas) {
  const std::regex zero("^(0(\\.0*)?(e[+-]?0+)?,?)*$");
  for (const auto& o : omegas) {
    std::string compact;
    for (char c : o) {
      if (c != ' ') compact += c;
    }
    if (!std::regex_match(compact, zero)) return false;
  }
  return true;
}

TEST_F(Security, WithoutACertificateNothingIsSeenAndNothingMoves) {
  SecuredRun run;
  const std::string keys = SecuredRun::Security_keys();
  // The secured observer sees the propellers, still.
  auto still = applied(keys, 5);
  ASSERT_EQ(still.size(), 5u);
  EXPECT_TRUE(all_still(still));
  // A participant without a certificate: nothing arrives, and its commands move nothing.
  auto blind = devre(on_domain({"echo", kApplied, "-n", "1", "--timeout", "8", "--security", "off"}),
                     std::chrono::seconds(30));
  EXPECT_EQ(blind.exit_code, 1) << blind.out << blind.err;
  EXPECT_EQ(blind.out.find("omega"), std::string::npos) << blind.out;
  {
    Process intruder({kDevre, "pub", kThrusters, R"({"omega_radps": [150, 150, 0, 0]})", "--rate", "20",
                      "--duration", "30", "--security", "off", "--domain", test::domain()});
    auto seen = applied(keys, 40);  // two seconds of the propellers while the intruder commands
    EXPECT_EQ(seen.size(), 40u);
    EXPECT_TRUE(all_still(seen)) << seen.front();
    // The run says whom it ignores: the intruder's process, by the id its GUID carries.
    const std::string said = "refused a participant without a certificate (process " + std::to_string(intruder.pid()) + ",";
    EXPECT_TRUE(test::eventually([&] { return run.process().err().find(said) != std::string::npos; }, std::chrono::seconds(20)))
        << run.process().err();
    intruder.signal(SIGINT);
    intruder.wait(std::chrono::seconds(10));
  }
  // The control: the same command under the low level's identity moves them.
  {
    Process lowlevel({kDevre, "pub", kThrusters, R"({"omega_radps": [150, 150, 0, 0]})", "--rate", "20",
                      "--duration", "40", "--keystore", keys, "--identity", "lowlevel", "--domain", test::domain()});
    EXPECT_TRUE(test::eventually([&] { return !all_still(applied(keys, 2)); }, std::chrono::seconds(60)));
    lowlevel.signal(SIGINT);
    lowlevel.wait(std::chrono::seconds(10));
  }
}

TEST_F(Security, AnIdentityWithoutThePermissionIsRefusedAndSaysSo) {
  const auto r = devre(on_domain({"pub", kThrusters, R"({"omega_radps": [150, 150, 0, 0]})", "--keystore",
                                  keys().string(), "--identity", "observer"}),
                       std::chrono::seconds(30));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("identity observer refused"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(kThrusters), std::string::npos) << r.err;
}

TEST_F(Security, AnExpiredIdentityIsRefusedAndCheckSaysSo) {
  // A copy of the keystore whose observer has a certificate that ends now (valid from an hour
  // ago: the skew the keystore allows). Waiting for it to pass is wall time by nature.
  const fs::path dir = root() / "expired";
  fs::remove_all(dir);
  fs::copy(stale(), dir, fs::copy_options::recursive);
  security::Keystore keys(dir);
  const auto grants = security::tool_grants();
  const auto observer = std::find_if(grants.begin(), grants.end(), [](const auto& g) { return g.name == "observer"; });
  ASSERT_NE(observer, grants.end());
  ASSERT_EQ(keys.add(*observer, 0), security::Keystore::Added::kRenewed);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  auto r = devre({"security", "check", dir.string()});
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex("observer: certificate has expired"))) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex("operator: [0-9]+ days left"))) << r.out;
  r = devre(on_domain({"echo", kApplied, "-n", "1", "--timeout", "5", "--keystore", dir.string(), "--identity", "observer"}),
            std::chrono::seconds(30));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("identity observer refused"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("expired"), std::string::npos) << r.err;
}

TEST_F(Security, ARevokedIdentityIsRefused) {
  // By its own process, with the current list.
  auto r = devre(on_domain({"echo", kApplied, "-n", "1", "--timeout", "5", "--keystore", keys().string(),
                            "--identity", "operator"}),
                 std::chrono::seconds(30));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("identity operator refused"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("revoked"), std::string::npos) << r.err;
  // By the running components, when it comes with a copy of the keystore from before: it sees
  // nothing, and they say whom they refused, in their heartbeat.
  SecuredRun run;
  ASSERT_EQ(applied(SecuredRun::Security_keys(), 1).size(), 1u);
  r = devre(on_domain({"echo", kApplied, "-n", "1", "--timeout", "8", "--keystore", stale().string(),
                       "--identity", "operator"}),
            std::chrono::seconds(30));
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  std::string health;
  EXPECT_TRUE(test::eventually(
      [&] {
        const auto h = devre(on_domain({"echo", name(topics::kHealth), "--json", "-n", "8", "--timeout", "20", "--keystore",
                                        keys().string()}),
                             std::chrono::seconds(40));
        health = h.out;
        return h.out.find("revoked") != std::string::npos;
      },
      std::chrono::seconds(90)))
      << health;
  // Whom (the identity its secured GUID names) and why.
  const std::regex whom(R"(refused identity operator \(participant [0-9a-f]{2}(\.[0-9a-f]{2}){11}\): [^\n"]*revoked)");
  EXPECT_TRUE(std::regex_search(health, whom)) << health;
  EXPECT_TRUE(std::regex_search(run.process().err(), whom)) << run.process().err();
}

// The UDP payloads on the loopback interface to the ports of one DDS domain (RTPS: 7400 + 250 x
// domain, 250 ports each), while it runs: the test's own traffic, not its neighbours' in the
// suite. Needs CAP_NET_RAW (the suite runs as root).
class LoopbackCapture {
 public:
  explicit LoopbackCapture(int domain) : first_port_(7400 + 250 * domain) {
    fd_ = ::socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
    if (fd_ < 0) return;
    sockaddr_ll addr{};
    addr.sll_family = AF_PACKET;
    addr.sll_protocol = htons(ETH_P_ALL);
    addr.sll_ifindex = static_cast<int>(::if_nametoindex("lo"));
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      ::close(fd_);
      fd_ = -1;
      return;
    }
    thread_ = std::thread([this] {
      std::vector<char> frame(1 << 16);
      while (!stop_) {
        pollfd p{fd_, POLLIN, 0};
        if (::poll(&p, 1, 50) <= 0) continue;
        const ssize_t n = ::recv(fd_, frame.data(), frame.size(), 0);
        keep(reinterpret_cast<const unsigned char*>(frame.data()), n);
      }
    });
  }
  ~LoopbackCapture() { stop(); }
  bool ok() const { return fd_ >= 0; }
  const std::string& stop() {
    if (thread_.joinable()) {
      stop_ = true;
      thread_.join();
      ::close(fd_);
    }
    return bytes_;
  }

 private:
  // Ethernet (14 bytes on lo), IPv4, UDP to one of the domain's ports: the payload.
  void keep(const unsigned char* f, ssize_t n) {
    if (n < 14 + 20 + 8 || f[12] != 0x08 || f[13] != 0x00) return;
    const unsigned char* ip = f + 14;
    const std::size_t ihl = static_cast<std::size_t>(ip[0] & 0x0f) * 4;
    if ((ip[0] >> 4) != 4 || ip[9] != 17 || static_cast<ssize_t>(14 + ihl + 8) > n) return;
    const unsigned char* udp = ip + ihl;
    const int port = (udp[2] << 8) | udp[3];
    if (port < first_port_ || port >= first_port_ + 250) return;
    bytes_.append(reinterpret_cast<const char*>(udp + 8), static_cast<std::size_t>(n) - 14 - ihl - 8);
  }

  int first_port_;
  int fd_ = -1;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::string bytes_;
};

// The loopback bytes of thruster_test while a sentinel is published on actuators/thrusters, over
// UDP only (no shared memory), secured or not.
std::string capture_run(bool secured, const std::string& sentinel) {
  std::vector<std::string> env{"DEVRE_SHM=0"};
  std::vector<std::string> security = secured ? std::vector<std::string>{"--keystore", SecuredRun::Security_keys()}
                                              : std::vector<std::string>{"--security", "off"};
  LoopbackCapture capture(std::stoi(test::domain()));
  EXPECT_TRUE(capture.ok()) << "no packet socket on lo (CAP_NET_RAW)";
  std::vector<std::string> run_args{kDevre, "run", kSource + "/scenarios/thruster_test.yaml", "--domain", test::domain(),
                                    "--duration", "60"};
  run_args.insert(run_args.end(), security.begin(), security.end());
  Process run(run_args, env);
  std::vector<std::string> pub{kDevre, "pub", kThrusters, R"({"omega_radps": [150, 150, 0, 0]})",
                               "--rate", "20", "--duration", "60", "--from", sentinel, "--domain", test::domain()};
  pub.insert(pub.end(), security.begin(), security.end());
  if (secured) pub.insert(pub.end(), {"--identity", "lowlevel"});
  Process publisher(pub, env);
  // Until the command has moved the propellers: the sentinel's samples went through.
  std::vector<std::string> echo{kDevre, "echo", kApplied, "--json", "-n", "1", "--timeout", "30",
                                "--domain", test::domain()};
  echo.insert(echo.end(), security.begin(), security.end());
  EXPECT_TRUE(test::eventually(
      [&] {
        const auto r = test::run(echo, std::chrono::seconds(40), env);
        return r.out.find("150") != std::string::npos;
      },
      std::chrono::seconds(90)));
  publisher.signal(SIGINT);
  publisher.wait(std::chrono::seconds(10));
  run.signal(SIGINT);
  run.wait(std::chrono::seconds(20));
  return capture.stop();
}

TEST_F(Security, TheWireCarriesNeitherDataNorTopicNamesInClear) {
  const std::string sentinel = "devre-sentinel-7e1f4c";
  const std::string plain = capture_run(false, sentinel);
  ASSERT_NE(plain.find(sentinel), std::string::npos) << "the capture's control: a plain run shows the sentinel";
  ASSERT_NE(plain.find(kThrusters), std::string::npos);
  const std::string secured = capture_run(true, sentinel);
  EXPECT_GT(secured.size(), 10000u);
  EXPECT_EQ(secured.find(sentinel), std::string::npos);
  // DDS-Security sends each participant's signed permissions document in the clear during the
  // handshake (its grants name topics, docs/SECURITY.md); outside those documents, no topic name
  // and no type name is on the wire.
  ASSERT_NE(secured.find("<permissions>"), std::string::npos);
  std::string outside;
  for (std::size_t at = 0; at < secured.size();) {
    const std::size_t doc = secured.find("<?xml", at);
    outside += secured.substr(at, doc == std::string::npos ? std::string::npos : doc - at);
    if (doc == std::string::npos) break;
    const std::size_t end = secured.find("</dds>", doc);
    at = end == std::string::npos ? secured.size() : end + 6;
  }
  ASSERT_LT(outside.size(), secured.size());
  for (const std::string& topic : {kThrusters, kApplied, name(topics::kHealth), name(topics::kSources)}) {
    EXPECT_EQ(outside.find(topic), std::string::npos) << topic << " in clear";
  }
  EXPECT_EQ(outside.find("devre::"), std::string::npos) << "a type name in clear";
}

}  // namespace
}  // namespace devre
