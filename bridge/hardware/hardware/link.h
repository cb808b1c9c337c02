#pragma once
// DeviceLink: the line to one physical device, a serial port (termios, raw 8N1) or a UDP socket,
// kept open by a thread of its own that reconnects when the device disappears (cable pulled,
// USB adapter re-enumerated, emulator restarted) and cuts what arrives into NMEA sentences.
// No DDS: a driver component hands each parsed sentence to its decoder and publishes the result.
//
//   port  /dev/ttyUSB0, a relative path (from the working directory), or
//         udp://0.0.0.0:PORT (receive datagrams on PORT) or udp://HOST:PORT (a device at HOST:
//         send to it, receive its answers)
//
// Every line received is counted exactly once: good (used by the decoder), bad checksum,
// malformed (no checksum, not a sentence, bad fields, overlong), dropped (valid, not used; or
// bytes that could not be sent).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>

#include "hardware/nmea.h"

namespace devre::hardware {

struct LinkOptions {
  std::string port;
  int baud = 4800;           // serial only; NMEA 0183's own rate
  double reconnect_s = 0.5;  // between attempts to open a port that is not there
};

struct LinkCounts {
  std::string port;
  bool connected = false;
  std::uint64_t good = 0, bad_checksum = 0, malformed = 0, dropped = 0;
  std::uint64_t disconnects = 0;  // times an open port was lost
  double silent_s = 0.0;          // since the last good sentence (or since start) [s]
  std::string last_error;         // why the port is not open, or the last bad line's reason
};

// Baud rates a serial port accepts.
bool valid_baud(int baud);

class DeviceLink {
 public:
  // The device's decoder: what it made of a valid sentence (kGood, kDropped or kMalformed).
  using Decoder = std::function<LineStatus(const Sentence&)>;
  // Told of every change between connected and not (from the link's thread).
  using StateHandler = std::function<void(bool connected, const std::string& why)>;

  DeviceLink(LinkOptions options, Decoder decoder, StateHandler on_state = {});
  ~DeviceLink();
  DeviceLink(const DeviceLink&) = delete;
  DeviceLink& operator=(const DeviceLink&) = delete;

  void start();
  void stop();
  // Sends bytes to the device (any thread); false, and counted dropped, when not connected.
  bool send(std::string_view bytes);
  LinkCounts counts() const;
  const std::string& port() const { return options_.port; }

 private:
  void run();
  bool open_port();
  void close_port(const std::string& why);
  void handle(const LineFramer::Line& line);
  void sleep_for(double s);

  LinkOptions options_;
  Decoder decoder_;
  StateHandler on_state_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::mutex wait_mutex_;
  std::condition_variable wait_cv_;

  mutable std::mutex mutex_;  // fd_ for send(), the counts' strings
  int fd_ = -1;
  bool udp_ = false;
  bool udp_listen_ = false;
  LineFramer framer_;
  LinkCounts counts_;
  std::chrono::steady_clock::time_point last_good_;
};

// A pseudo-terminal pair for the emulator: the master end is the device; the slave end, raw,
// is the "serial port" a driver opens, reachable through a symlink at `link_path`. The emulator
// keeps a slave descriptor open (so the master never reads a hang-up while no driver is there).
class Pty {
 public:
  // Creates the pair and the symlink (replacing a stale one). Throws std::system_error.
  explicit Pty(std::string link_path);
  ~Pty();
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;

  int master_fd() const { return master_; }
  const std::string& slave_path() const { return slave_path_; }
  const std::string& link_path() const { return link_path_; }
  // Writes to the device side; false if it would block (nobody reads) or failed.
  bool write(std::string_view bytes);
  // Reads what the driver wrote, without blocking; empty if nothing.
  std::string read_available();

 private:
  std::string link_path_;
  std::string slave_path_;
  int master_ = -1;
  int slave_ = -1;
};

}  // namespace devre::hardware
