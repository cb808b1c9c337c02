#include "hardware/link.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace devre::hardware {
namespace {

speed_t baud_constant(int baud) {
  switch (baud) {
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    default: return B0;
  }
}

std::string errno_text(const std::string& what) { return what + ": " + std::strerror(errno); }

// Raw 8N1, no flow control, reads return what is there.
bool make_raw(int fd, speed_t speed) {
  termios t{};
  if (tcgetattr(fd, &t) != 0) return false;
  cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS | CSTOPB | PARENB);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (speed != B0) {
    cfsetispeed(&t, speed);
    cfsetospeed(&t, speed);
  }
  return tcsetattr(fd, TCSANOW, &t) == 0;
}

struct UdpAddress {
  std::string host;
  int port = 0;
};

std::optional<UdpAddress> parse_udp(const std::string& port) {
  const std::string prefix = "udp://";
  if (port.rfind(prefix, 0) != 0) return std::nullopt;
  const std::string rest = port.substr(prefix.size());
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos) return UdpAddress{"", -1};
  UdpAddress a;
  a.host = rest.substr(0, colon);
  char* end = nullptr;
  const long p = std::strtol(rest.c_str() + colon + 1, &end, 10);
  a.port = (end != nullptr && *end == '\0' && p > 0 && p < 65536) ? static_cast<int>(p) : -1;
  return a;
}

}  // namespace

bool valid_baud(int baud) { return baud_constant(baud) != B0; }

DeviceLink::DeviceLink(LinkOptions options, Decoder decoder, StateHandler on_state)
    : options_(std::move(options)), decoder_(std::move(decoder)), on_state_(std::move(on_state)) {
  counts_.port = options_.port;
  last_good_ = std::chrono::steady_clock::now();
}

DeviceLink::~DeviceLink() { stop(); }

void DeviceLink::start() {
  if (thread_.joinable()) return;
  stop_.store(false);
  last_good_ = std::chrono::steady_clock::now();
  thread_ = std::thread([this] { run(); });
}

void DeviceLink::stop() {
  {
    std::lock_guard<std::mutex> lock(wait_mutex_);
    stop_.store(true);
  }
  wait_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  counts_.connected = false;
}

void DeviceLink::sleep_for(double s) {
  std::unique_lock<std::mutex> lock(wait_mutex_);
  wait_cv_.wait_for(lock, std::chrono::duration<double>(s), [this] { return stop_.load(); });
}

bool DeviceLink::open_port() {
  int fd = -1;
  std::string error;
  if (const auto udp = parse_udp(options_.port)) {
    if (udp->port < 0) {
      error = "bad UDP address (udp://HOST:PORT)";
    } else {
      fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
      const bool listen = udp->host.empty() || udp->host == "0.0.0.0";
      sockaddr_in a{};
      a.sin_family = AF_INET;
      a.sin_port = htons(static_cast<std::uint16_t>(udp->port));
      if (fd < 0) {
        error = errno_text("socket");
      } else if (listen) {
        const int one = 1;
        ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
        a.sin_addr.s_addr = htonl(INADDR_ANY);
        if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) error = errno_text("bind");
      } else {
        addrinfo hints{};
        hints.ai_family = AF_INET;
        hints.ai_socktype = SOCK_DGRAM;
        addrinfo* res = nullptr;
        if (::getaddrinfo(udp->host.c_str(), nullptr, &hints, &res) != 0 || res == nullptr) {
          error = "cannot resolve " + udp->host;
        } else {
          a.sin_addr = reinterpret_cast<sockaddr_in*>(res->ai_addr)->sin_addr;
          ::freeaddrinfo(res);
          if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) error = errno_text("connect");
        }
      }
      std::lock_guard<std::mutex> lock(mutex_);
      udp_ = true;
      udp_listen_ = listen;
    }
  } else {
    fd = ::open(options_.port.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
      error = errno_text("open");
    } else if (!::isatty(fd)) {
      error = "not a serial port (terminal)";
    } else if (!make_raw(fd, baud_constant(options_.baud))) {
      error = errno_text("termios");
    } else {
      ::tcflush(fd, TCIFLUSH);  // what waited in the driver's absence is old: not a measurement
    }
  }
  if (!error.empty()) {
    if (fd >= 0) ::close(fd);
    std::lock_guard<std::mutex> lock(mutex_);
    counts_.last_error = options_.port + ": " + error;
    return false;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    fd_ = fd;
    counts_.connected = true;
    counts_.last_error.clear();
  }
  framer_.reset();
  if (on_state_) on_state_(true, "");
  return true;
}

void DeviceLink::close_port(const std::string& why) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    counts_.connected = false;
    ++counts_.disconnects;
    counts_.last_error = options_.port + ": " + why;
  }
  framer_.reset();
  if (on_state_) on_state_(false, options_.port + ": " + why);
}

void DeviceLink::handle(const LineFramer::Line& line) {
  LineStatus status = LineStatus::kOverlong;
  std::string why = "longer than 82 characters";
  if (!line.overlong) {
    Parsed p = parse_sentence(line.text);
    status = p.status;
    why = p.why;
    if (status == LineStatus::kGood) {
      status = decoder_(p.sentence);
      if (status == LineStatus::kMalformed) why = "bad field in " + p.sentence.talker + p.sentence.type;
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  switch (status) {
    case LineStatus::kGood:
      ++counts_.good;
      last_good_ = std::chrono::steady_clock::now();
      return;
    case LineStatus::kBadChecksum: ++counts_.bad_checksum; break;
    case LineStatus::kDropped: ++counts_.dropped; return;
    case LineStatus::kNoChecksum:
    case LineStatus::kMalformed:
    case LineStatus::kOverlong: ++counts_.malformed; break;
  }
  counts_.last_error = options_.port + ": " + why;
}

void DeviceLink::run() {
  char buf[512];
  while (!stop_.load()) {
    int fd;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      fd = fd_;
    }
    if (fd < 0) {
      if (!open_port()) sleep_for(options_.reconnect_s);
      continue;
    }
    pollfd p{fd, POLLIN, 0};
    const int r = ::poll(&p, 1, 100);
    if (r < 0) {
      if (errno != EINTR) close_port(errno_text("poll"));
      continue;
    }
    if (r == 0) continue;
    if ((p.revents & POLLIN) == 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL)) != 0) {
      close_port("device gone (hang-up)");
      continue;
    }
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n > 0) {
      for (const auto& line : framer_.feed(std::string_view(buf, static_cast<std::size_t>(n)))) handle(line);
      if (udp_) framer_.reset();  // a datagram carries whole sentences
    } else if (n == 0 && !udp_) {
      close_port("device gone (end of file)");
    } else if (n < 0 && errno != EAGAIN && errno != EINTR && !(udp_ && errno == ECONNREFUSED)) {
      close_port(errno_text("read"));
    }
  }
}

bool DeviceLink::send(std::string_view bytes) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (fd_ < 0 || (udp_ && udp_listen_)) {
    ++counts_.dropped;
    return false;
  }
  const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
  if (n != static_cast<ssize_t>(bytes.size())) {
    ++counts_.dropped;
    return false;
  }
  return true;
}

LinkCounts DeviceLink::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  LinkCounts c = counts_;
  c.silent_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_good_).count();
  return c;
}

Pty::Pty(std::string link_path) : link_path_(std::move(link_path)) {
  master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) {
    throw std::system_error(errno, std::generic_category(), "pseudo-terminal");
  }
  char name[128];
  if (::ptsname_r(master_, name, sizeof name) != 0) throw std::system_error(errno, std::generic_category(), "ptsname");
  slave_path_ = name;
  slave_ = ::open(name, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (slave_ < 0 || !make_raw(slave_, B0)) throw std::system_error(errno, std::generic_category(), slave_path_);
  ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
  std::error_code ec;
  const std::filesystem::path link(link_path_);
  if (link.has_parent_path()) std::filesystem::create_directories(link.parent_path(), ec);
  std::filesystem::remove(link, ec);
  std::filesystem::create_symlink(slave_path_, link, ec);
  if (ec) throw std::system_error(ec, "symlink " + link_path_);
}

Pty::~Pty() {
  std::error_code ec;
  // Only our own link: a newer emulator may have replaced it.
  if (std::filesystem::is_symlink(link_path_, ec) && std::filesystem::read_symlink(link_path_, ec) == slave_path_) {
    std::filesystem::remove(link_path_, ec);
  }
  if (slave_ >= 0) ::close(slave_);
  if (master_ >= 0) ::close(master_);
}

bool Pty::write(std::string_view bytes) {
  const ssize_t n = ::write(master_, bytes.data(), bytes.size());
  return n == static_cast<ssize_t>(bytes.size());
}

std::string Pty::read_available() {
  std::string out;
  char buf[512];
  while (true) {
    const ssize_t n = ::read(master_, buf, sizeof buf);
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  return out;
}

}  // namespace devre::hardware
