#include "hardware/emulator.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <system_error>

#include "devre/units.h"

namespace devre::hardware {
namespace {

constexpr double kMpsToKnots = 3600.0 / 1852.0;

std::uint64_t mix(std::uint64_t seed, const std::string& name) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ULL;
  h ^= seed + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  return h;
}

int udp_port_of(const std::string& port) {
  const auto colon = port.rfind(':');
  return colon == std::string::npos ? -1 : std::atoi(port.c_str() + colon + 1);
}

}  // namespace

// One device's end of the line: a pseudo-terminal or a UDP socket.
struct Emulator::Port {
  std::string path;
  bool server = false;  // thrusters: answer the sender
  std::unique_ptr<Pty> pty;
  int fd = -1;
  sockaddr_in peer{};
  bool have_peer = false;

  bool udp() const { return path.rfind("udp://", 0) == 0; }
  bool plugged() const { return pty != nullptr || fd >= 0; }

  void open() {
    if (!udp()) {
      pty = std::make_unique<Pty>(path);
      return;
    }
    const int p = udp_port_of(path);
    if (p <= 0 || p > 65535) throw std::invalid_argument(path + ": bad UDP port");
    fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd < 0) throw std::system_error(errno, std::generic_category(), "socket");
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(p));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (server) {
      if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
        throw std::system_error(errno, std::generic_category(), "bind " + path);
      }
    } else {
      peer = a;  // a listening driver on this machine
      have_peer = true;
    }
  }

  void close() {
    pty.reset();
    if (fd >= 0) ::close(fd);
    fd = -1;
    have_peer = server ? false : have_peer;
  }

  bool write(const std::string& bytes) {
    if (pty) return pty->write(bytes);
    if (fd < 0 || !have_peer) return false;
    return ::sendto(fd, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&peer), sizeof peer) ==
           static_cast<ssize_t>(bytes.size());
  }

  std::string read() {
    if (pty) return pty->read_available();
    std::string out;
    if (fd < 0) return out;
    char buf[512];
    while (true) {
      sockaddr_in from{};
      socklen_t len = sizeof from;
      const ssize_t n = ::recvfrom(fd, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &len);
      if (n <= 0) break;
      peer = from;
      have_peer = true;
      out.append(buf, static_cast<std::size_t>(n));
    }
    return out;
  }

  ~Port() { close(); }
};

struct Emulator::Sensor {
  EmulatedSensor cfg;
  Port port;
  std::mt19937_64 rng;
  std::normal_distribution<double> noise;
  double next_s = 0.0;
};

Emulator::Emulator(EmulatorOptions options)
    : options_(std::move(options)),
      model_(options_.vehicle),
      bottle_(options_.hull_volume_m3, options_.bottle_volume_m3, options_.initial_bottle_bar) {
  state_ = model_.make_state(options_.initial_eta);
  target_radps_.assign(options_.vehicle.thrusters.size(), 0.0);
  for (const auto& cfg : options_.sensors) {
    auto s = std::make_unique<Sensor>();
    s->cfg = cfg;
    s->port.path = cfg.driver.link.port;
    s->port.open();
    s->rng.seed(mix(options_.seed, cfg.name));
    s->noise = std::normal_distribution<double>(cfg.error_mean, cfg.error_sigma);
    sensors_.push_back(std::move(s));
  }
  if (options_.thrusters) {
    thruster_port_ = std::make_unique<Port>();
    thruster_port_->path = options_.thrusters->link.port;
    thruster_port_->server = true;
    thruster_port_->open();
  }
  bottle_.update(sensors_core::pressure_bar(options_.water, state_.eta(2)));
}

Emulator::~Emulator() = default;

std::vector<std::string> Emulator::devices() const {
  std::vector<std::string> out;
  for (const auto& s : sensors_) out.push_back(s->cfg.name);
  if (thruster_port_) out.push_back("thrusters");
  return out;
}

Emulator::Port* Emulator::port_of(const std::string& device) {
  for (auto& s : sensors_) {
    if (s->cfg.name == device) return &s->port;
  }
  if (device == "thrusters" && thruster_port_) return thruster_port_.get();
  std::string all;
  for (const auto& d : devices()) all += (all.empty() ? "" : ", ") + d;
  throw std::invalid_argument("no emulated device '" + device + "' (allowed: " + all + ")");
}

std::string Emulator::endpoint(const std::string& device) {
  Port* p = port_of(device);
  if (!p->plugged()) return "unplugged";
  if (p->pty) return p->path + " -> " + p->pty->slave_path();
  return p->path;
}

void Emulator::unplug(const std::string& device) { port_of(device)->close(); }

void Emulator::replug(const std::string& device) {
  Port* p = port_of(device);
  if (!p->plugged()) p->open();
  if (p == thruster_port_.get()) thruster_framer_.reset();
}

std::vector<double> Emulator::applied_radps() const {
  std::vector<double> out;
  for (std::size_t i = 0; i < target_radps_.size(); ++i) out.push_back(state_.omega_radps(static_cast<int>(i)));
  return out;
}

void Emulator::serve_thrusters() {
  if (!thruster_port_) return;
  const std::string bytes = thruster_port_->read();
  if (bytes.empty()) return;
  for (const auto& line : thruster_framer_.feed(bytes)) {
    const Parsed p = line.overlong ? Parsed{} : parse_sentence(line.text);
    ThrusterReading r;
    if (p.status == LineStatus::kGood) r = decode_thruster_command(p.sentence);
    if (r.status != LineStatus::kGood || r.frame.omega_radps.size() != target_radps_.size()) {
      ++stats_.frames_bad;
      continue;
    }
    bool finite = true;
    for (double w : r.frame.omega_radps) finite = finite && std::isfinite(w);
    if (!finite) {
      ++stats_.frames_bad;
      continue;
    }
    ++stats_.frames_good;
    target_radps_ = r.frame.omega_radps;
    last_frame_s_ = time_s_;
    stats_.watchdog_stopped = false;
    ThrusterFrame status;
    status.seq = r.frame.seq;
    status.omega_radps = applied_radps();
    status.watchdog_stopped = false;
    if (thruster_port_->write(make_thruster_status(status))) ++stats_.sentences_out;
    else ++stats_.sentences_dropped;
    last_status_s_ = time_s_;
  }
}

void Emulator::send_board_status() {
  // Without commands the board still says how it is, ten times a second (W: watchdog holds).
  if (!thruster_port_ || time_s_ - last_status_s_ < 0.1) return;
  ThrusterFrame status;
  status.seq = 0;
  status.omega_radps = applied_radps();
  status.watchdog_stopped = stats_.watchdog_stopped;
  if (thruster_port_->write(make_thruster_status(status))) ++stats_.sentences_out;
  else ++stats_.sentences_dropped;
  last_status_s_ = time_s_;
}

void Emulator::sample(Sensor& s) {
  const double e = s.noise(s.rng);
  const auto& eta = state_.eta;
  char body[80];
  switch (s.cfg.kind) {
    case DeviceKind::kCompass: {
      const double h = sensors_core::compass_heading_deg(eta(5), e);
      if (s.cfg.driver.sentence == "HDG") std::snprintf(body, sizeof body, "HCHDG,%.1f,0.0,E,0.0,E", h);
      else std::snprintf(body, sizeof body, "HEHDT,%.1f,T", h);
      break;
    }
    case DeviceKind::kSpeed: {
      const auto& c = options_.vehicle.current_E_mps;
      const double rel = sensors_core::relative_surge_mps(
          {state_.nu(0), eta(3), eta(4), eta(5), c.x(), c.y(), c.z()});
      const double v = sensors_core::water_speed_reading_mps(rel, s.cfg.dead_zone_mps, e);
      const double h = wrap_360_deg(rad_to_deg(eta(5)));
      std::snprintf(body, sizeof body, "VWVHW,%.1f,T,,M,%.3f,N,%.3f,K", h, v * kMpsToKnots, v * 3.6);
      break;
    }
    case DeviceKind::kDepth:
      std::snprintf(body, sizeof body, "YXXDR,P,%.5f,B,%s", sensors_core::pressure_bar(options_.water, eta(2) + e),
                    s.cfg.driver.transducer.c_str());
      break;
    case DeviceKind::kBottle:
      std::snprintf(body, sizeof body, "YXXDR,P,%.4f,B,%s", bottle_.bottle_bar() + e, s.cfg.driver.transducer.c_str());
      break;
    case DeviceKind::kLeak:  // the emulated hull is dry
      std::snprintf(body, sizeof body, "YXXDR,S,0,,%s", s.cfg.driver.transducer.c_str());
      break;
    case DeviceKind::kThrusters: return;
  }
  if (s.port.write(make_sentence(body))) ++stats_.sentences_out;
  else ++stats_.sentences_dropped;
}

void Emulator::advance(double dt_s) {
  const double h = options_.vehicle.dt_s;
  pending_s_ += dt_s;
  while (pending_s_ >= h * 0.999) {
    pending_s_ -= h;
    serve_thrusters();
    if (thruster_port_ && time_s_ - last_frame_s_ > options_.thrusters->watchdog_s) {
      if (!stats_.watchdog_stopped) ++stats_.watchdog_trips;
      stats_.watchdog_stopped = true;
      std::fill(target_radps_.begin(), target_radps_.end(), 0.0);
    }
    dynamics::ThrusterVector omega = dynamics::ThrusterVector::Zero();
    for (std::size_t i = 0; i < target_radps_.size(); ++i) omega(static_cast<int>(i)) = target_radps_[i];
    (void)model_.step(state_, omega, h);  // a diverged step leaves the state as it was
    time_s_ += h;
    send_board_status();
    bottle_.update(sensors_core::pressure_bar(options_.water, state_.eta(2)));
    for (auto& s : sensors_) {
      if (time_s_ + 1e-9 < s->next_s) continue;
      sample(*s);
      s->next_s += 1.0 / s->cfg.rate_hz;
      if (s->next_s <= time_s_) s->next_s = time_s_ + 1.0 / s->cfg.rate_hz;
    }
  }
}

}  // namespace devre::hardware
