// devre doctor: what docs/LAB.md's troubleshooting checks by hand, one line per check with what
// to do when it fails. Exit 0 when nothing failed (warnings allowed), 1 otherwise.

#include <arpa/inet.h>
#include <grp.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/statvfs.h>
#include <sys/timex.h>
#include <sys/types.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "commands.h"
#include "registry.h"
#include "security/keystore.h"
#include "devre/runtime/install.h"
#include "devre/runtime/version.h"

namespace devre::cli {
namespace {

namespace fs = std::filesystem;

enum class Verdict { kOk, kWarn, kFail, kInfo };

class Report {
 public:
  void add(Verdict v, const std::string& check, const std::string& what, const std::string& todo = "") {
    static const char* const kTags[] = {"ok  ", "warn", "FAIL", "    "};
    std::cout << kTags[static_cast<int>(v)] << "  " << check << ": " << what;
    if (!todo.empty()) std::cout << " -> " << todo;
    std::cout << '\n';
    if (v == Verdict::kFail) ++failures_;
    if (v == Verdict::kWarn) ++warnings_;
  }
  int failures() const { return failures_; }
  int warnings() const { return warnings_; }

 private:
  int failures_ = 0;
  int warnings_ = 0;
};

struct Interface {
  std::string name;
  std::string address;
  bool up = false;
  bool multicast = false;
  bool loopback = false;
};

std::vector<Interface> ipv4_interfaces() {
  std::vector<Interface> out;
  ifaddrs* list = nullptr;
  if (::getifaddrs(&list) != 0) return out;
  for (ifaddrs* a = list; a != nullptr; a = a->ifa_next) {
    if (a->ifa_addr == nullptr || a->ifa_addr->sa_family != AF_INET) continue;
    char text[INET_ADDRSTRLEN] = {};
    ::inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(a->ifa_addr)->sin_addr, text, sizeof text);
    out.push_back({a->ifa_name, text, (a->ifa_flags & IFF_UP) != 0, (a->ifa_flags & IFF_MULTICAST) != 0,
                   (a->ifa_flags & IFF_LOOPBACK) != 0});
  }
  ::freeifaddrs(list);
  return out;
}

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

void check_interfaces(Report& r) {
  const auto ifs = ipv4_interfaces();
  std::vector<std::string> lab;
  for (const auto& i : ifs) {
    if (i.up && !i.loopback) lab.push_back(i.name + " " + i.address + (i.multicast ? "" : " (no multicast)"));
  }
  if (lab.empty()) {
    r.add(Verdict::kWarn, "interfaces", "only the loopback is up: runs on this machine work, a lab does not",
          "connect this machine to the lab network (docs/LAB.md)");
  } else {
    std::string joined;
    for (const auto& l : lab) joined += (joined.empty() ? "" : ", ") + l;
    r.add(Verdict::kOk, "interfaces", joined);
  }
  if (const char* env = std::getenv("DEVRE_INTERFACE"); env != nullptr && *env != '\0') {
    for (const auto& want : split_commas(env)) {
      bool found = false;
      for (const auto& i : ifs) found = found || (i.up && i.address == want);
      if (found) {
        r.add(Verdict::kOk, "DEVRE_INTERFACE", want + " is up on this machine");
      } else {
        r.add(Verdict::kFail, "DEVRE_INTERFACE", want + " is no address of an interface that is up",
              "set DEVRE_INTERFACE to this machine's address on the lab network (ip -4 addr)");
      }
    }
  }
}

// A datagram to the RTPS discovery group, looped back to this machine: multicast discovery works
// at least between the processes of this machine, and the route says which interface carries it.
void check_multicast(Report& r, int domain) {
  const std::string group = "239.255.0.1";
  const int port = 7400 + 250 * domain + 200;  // in the domain's block, beyond its RTPS ports (+0..+75)
  const int rx = ::socket(AF_INET, SOCK_DGRAM, 0);
  const int tx = ::socket(AF_INET, SOCK_DGRAM, 0);
  auto close_both = [&] {
    if (rx >= 0) ::close(rx);
    if (tx >= 0) ::close(tx);
  };
  int one = 1;
  ::setsockopt(rx, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in any{};
  any.sin_family = AF_INET;
  any.sin_port = htons(static_cast<std::uint16_t>(port));
  any.sin_addr.s_addr = htonl(INADDR_ANY);
  ip_mreq join{};
  ::inet_pton(AF_INET, group.c_str(), &join.imr_multiaddr);
  join.imr_interface.s_addr = htonl(INADDR_ANY);
  if (rx < 0 || tx < 0 || ::bind(rx, reinterpret_cast<sockaddr*>(&any), sizeof any) != 0 ||
      ::setsockopt(rx, IPPROTO_IP, IP_ADD_MEMBERSHIP, &join, sizeof join) != 0) {
    r.add(Verdict::kFail, "multicast", "cannot join " + group + ": " + std::strerror(errno),
          "add a route for 224.0.0.0/4 (ip route add 224.0.0.0/4 dev IFACE), or use discovery servers "
          "(docs/LAB.md)");
    close_both();
    return;
  }
  sockaddr_in to = any;
  to.sin_addr = join.imr_multiaddr;
  const char probe[] = "devre-doctor";
  // Connected, so that the route picks the source address before anything is sent.
  if (::connect(tx, reinterpret_cast<sockaddr*>(&to), sizeof to) != 0 ||
      ::send(tx, probe, sizeof probe, 0) < 0) {
    r.add(Verdict::kFail, "multicast", "no route to " + group + ": " + std::strerror(errno),
          "add a route for 224.0.0.0/4, or use discovery servers or DEVRE_PEERS (docs/LAB.md)");
    close_both();
    return;
  }
  sockaddr_in local{};
  socklen_t len = sizeof local;
  ::getsockname(tx, reinterpret_cast<sockaddr*>(&local), &len);
  char via[INET_ADDRSTRLEN] = {};
  ::inet_ntop(AF_INET, &local.sin_addr, via, sizeof via);
  pollfd p{rx, POLLIN, 0};
  char buf[64];
  const bool got =
      ::poll(&p, 1, 500) == 1 && ::recv(rx, buf, sizeof buf, 0) == static_cast<ssize_t>(sizeof probe);
  if (got) {
    r.add(Verdict::kOk, "multicast", group + " looped back on this machine (sent from " + via + ")");
  } else {
    r.add(Verdict::kFail, "multicast", group + ": a datagram sent was not received back within 0.5 s",
          "a firewall drops multicast: allow UDP to " + group + ", or use discovery servers (docs/LAB.md)");
  }
  close_both();
}

// The domain's unicast discovery ports (7410 + 250 d + 2 p): each one bound is a participant of
// this machine on the domain. Another run on the same domain mixes with yours.
void check_domain(Report& r, int domain) {
  if (domain < 0 || domain > 232) {
    r.add(Verdict::kFail, "domain", "domain id " + std::to_string(domain) + " is outside [0, 232]",
          "set DEVRE_DOMAIN_ID (or --domain) to 0..232");
    return;
  }
  std::vector<int> taken;
  for (int p = 0; p < 32; ++p) {
    const int port = 7410 + 250 * domain + 2 * p;
    const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_ANY);
    if (s >= 0 && ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 && errno == EADDRINUSE)
      taken.push_back(p);
    if (s >= 0) ::close(s);
  }
  const std::string range =
      std::to_string(7400 + 250 * domain) + "-" + std::to_string(7400 + 250 * domain + 75);
  if (taken.empty()) {
    r.add(Verdict::kOk, "domain",
          "domain " + std::to_string(domain) + " is free on this machine (UDP " + range + ")");
  } else {
    r.add(Verdict::kWarn, "domain",
          "domain " + std::to_string(domain) + " has " + std::to_string(taken.size()) +
              " participant(s) on this machine already (UDP " + range + "): a run started now joins them",
          "stop them, or choose another domain (DEVRE_DOMAIN_ID, --domain)");
  }
}

long read_long(const std::string& path) {
  std::ifstream in(path);
  long v = -1;
  in >> v;
  return v;
}

void check_socket_buffers(Report& r) {
  const long want = 4L << 20;
  for (const char* key : {"rmem_max", "wmem_max"}) {
    const long have = read_long(std::string("/proc/sys/net/core/") + key);
    if (have >= want) {
      r.add(Verdict::kOk, std::string("net.core.") + key, std::to_string(have) + " bytes");
    } else {
      r.add(Verdict::kWarn, std::string("net.core.") + key,
            std::to_string(have) + " bytes: large samples (local maps, recordings) may be dropped",
            "as root: sysctl -w net.core." + std::string(key) + "=" + std::to_string(want));
    }
  }
}

void check_shm(Report& r) {
  const fs::path dir = "/dev/shm";
  struct statvfs st {};
  if (::statvfs(dir.c_str(), &st) != 0 || ::access(dir.c_str(), W_OK) != 0) {
    r.add(Verdict::kWarn, "shared memory", "/dev/shm is missing or not writable: participants use UDP only",
          "mount a tmpfs on /dev/shm, or run with DEVRE_SHM=0");
    return;
  }
  const double free_mib = static_cast<double>(st.f_bavail) * static_cast<double>(st.f_frsize) / (1 << 20);
  int segments = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().filename().string().rfind("fastrtps_", 0) == 0) ++segments;
  }
  std::ostringstream what;
  what << "/dev/shm writable, " << static_cast<long>(free_mib) << " MiB free, " << segments
       << " Fast DDS file(s)";
  if (free_mib < 64) {
    r.add(Verdict::kWarn, "shared memory", what.str() + ": too little room for the transport's segments",
          "free /dev/shm (fastdds shm clean removes what dead processes left)");
  } else {
    r.add(Verdict::kOk, "shared memory", what.str());
  }
}

// The kernel's view of the clock discipline (what chrony or systemd-timesyncd maintain).
void check_clock(Report& r) {
  timex tx{};
  const int state = ::adjtimex(&tx);
  if (state == TIME_ERROR || (tx.status & STA_UNSYNC) != 0) {
    r.add(Verdict::kWarn, "clock",
          "not synchronised (no NTP/PTP discipline): stamps of different machines disagree",
          "on every machine of a lab: apt install chrony (lockstep runs on one machine do not need it)");
  } else {
    r.add(Verdict::kOk, "clock", "synchronised, estimated error " + std::to_string(tx.esterror) + " us");
  }
}

bool in_group(const char* name) {
  if (::geteuid() == 0) return true;
  const group* g = ::getgrnam(name);
  if (g == nullptr) return false;
  std::vector<gid_t> groups(static_cast<std::size_t>(std::max(::getgroups(0, nullptr), 0)));
  const int n = ::getgroups(static_cast<int>(groups.size()), groups.data());
  for (int i = 0; i < n; ++i) {
    if (groups[static_cast<std::size_t>(i)] == g->gr_gid) return true;
  }
  return ::getegid() == g->gr_gid;
}

void check_serial(Report& r, const Scenario* scenario) {
  const bool dialout = in_group("dialout");
  if (scenario == nullptr) {
    int ports = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator("/dev", ec)) {
      const std::string n = e.path().filename().string();
      if (n.rfind("ttyUSB", 0) == 0 || n.rfind("ttyACM", 0) == 0) ++ports;
    }
    r.add(dialout ? Verdict::kOk : Verdict::kWarn, "serial ports",
          std::to_string(ports) + " USB serial port(s); " +
              (dialout ? std::string("this user may open them") : "this user is not in the dialout group"),
          dialout ? "" : "usermod -aG dialout $USER, then log in again");
    return;
  }
  int drivers = 0;
  for (const auto& c : scenario->instances()) {
    if (c.source != SourceMode::kReal || !c.section.has("driver")) continue;
    const ConfigNode driver = c.section.child("driver");
    if (!driver.has("port")) continue;
    ++drivers;
    const std::string port = driver.string_or("port", "");
    if (::access(port.c_str(), F_OK) != 0) {
      r.add(Verdict::kFail, "serial " + c.name, port + " does not exist",
            "plug the device in, or point " + c.name +
                ".driver.port at it (docs/HARDWARE.md; `devre emulate` on a desk)");
    } else if (::access(port.c_str(), R_OK | W_OK) != 0) {
      r.add(Verdict::kFail, "serial " + c.name, port + " exists but this user cannot open it",
            dialout ? "check the device's permissions (ls -l " + port + ")"
                    : "usermod -aG dialout $USER, then log in again");
    } else {
      r.add(Verdict::kOk, "serial " + c.name, port + " can be opened");
    }
  }
  if (drivers == 0)
    r.add(Verdict::kInfo, "serial ports", "the scenario has no real device with a serial port");
}

void check_data(Report& r) {
  const fs::path dir = install::data_dir();
  std::error_code ec;
  const bool scenarios = fs::is_directory(dir / "scenarios", ec);
  const bool page = fs::is_regular_file(dir / "console" / "index.html", ec);
  if (!scenarios) {
    r.add(Verdict::kFail, "data", dir.string() + " has no scenarios/",
          "reinstall devre (cmake --install, or the package), or set DEVRE_DATA_DIR");
  } else if (!page) {
    r.add(Verdict::kWarn, "data", dir.string() + ": scenarios present, but no console page",
          "build it: npm ci in bridge/web/console, then rebuild (deploy/setup.sh build)");
  } else {
    r.add(Verdict::kOk, "data", dir.string() + " (console page, scenarios, worlds)");
  }
}

// The keystore this machine's runs would use (--keystore, DEVRE_SECURITY_KEYSTORE, the scenario's):
// its authorities, signatures and identities, and with a scenario whether each component is covered.
void check_security(Report& r, const BusOptions& bus, const Scenario* scenario) {
  const std::string dir = bus.resolve_keystore(scenario, "");
  if (dir.empty()) {
    r.add(Verdict::kInfo, "security", "off: no keystore (any participant on the domain may read and write)",
          "devre security init DIR; docs/SECURITY.md");
    return;
  }
  try {
    const security::Keystore keys(dir);
    const auto expected = scenario != nullptr ? security::grants_for(*scenario, builtin_registry()) : security::tool_grants();
    int bad = 0;
    std::string first;
    for (const auto& f : keys.check(expected)) {
      if (f.ok) continue;
      if (bad++ == 0) first = f.text;
    }
    if (bad == 0) {
      r.add(Verdict::kOk, "security", "keystore " + dir + ": " + std::to_string(keys.identities().size()) +
                                          " identities, signatures valid" + (scenario != nullptr ? ", the scenario covered" : ""));
    } else {
      r.add(Verdict::kFail, "security", "keystore " + dir + ": " + std::to_string(bad) + " problem(s), first: " + first,
            "devre security check " + dir + (scenario != nullptr ? " --scenario " + scenario->file().string() : ""));
    }
  } catch (const std::exception& e) {
    r.add(Verdict::kFail, "security", e.what(), "devre security init " + dir);
  }
}

}  // namespace

Action add_doctor(CLI::App& app) {
  struct Options {
    std::string scenario;
    BusOptions bus;
  };
  auto o = std::make_shared<Options>();
  app.add_option("--scenario", o->scenario,
                 "also check what this scenario needs: its domain, its real devices' serial ports")
      ->check(scenario_file());
  o->bus.add_to(app);
  app.footer(
      "Each check is one line: ok, warn (works, with a limit) or FAIL, and after -> what to do.\n"
      "Exit 0 when nothing failed, 1 otherwise. docs/LAB.md explains each check.");
  return [o] {
    std::shared_ptr<Scenario> scenario;
    if (!o->scenario.empty()) {
      scenario = load_scenario(o->scenario);
      if (!scenario) return 2;
    }
    Report r;
    int domain = 0;
    try {
      domain = o->bus.resolve_domain(scenario.get());
    } catch (const std::invalid_argument& e) {
      r.add(Verdict::kFail, "domain", e.what(), "set DEVRE_DOMAIN_ID to 0..232, or unset it");
    }
    r.add(Verdict::kInfo, "version", version::describe() + ", " + install::executable().string());
    check_data(r);
    check_interfaces(r);
    check_multicast(r, domain);
    check_domain(r, domain);
    check_socket_buffers(r);
    check_shm(r);
    check_clock(r);
    check_serial(r, scenario.get());
    check_security(r, o->bus, scenario.get());
    std::cout << r.failures() << " failed, " << r.warnings() << " warning(s)\n";
    return r.failures() == 0 ? 0 : 1;
  };
}

}  // namespace devre::cli
