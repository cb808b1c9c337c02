// bench_web_bridge: does the web bridge keep up, and how late are its messages? This process
// publishes 100-byte samples on sensors/sonar (the sensor profile) at a fixed rate, each stamped
// with the time of its write; `devre console` (its own process, the real bridge) forwards them to
// a WebSocket client in this process (Boost.Beast, subscribed to that one channel), and a bare
// DDS subscriber in this process is the baseline of the same run. Reported per load: published,
// received by the bare subscriber and by the WebSocket client, messages per second through the
// bridge, and latency (write -> arrival) median and 99th percentile for both.
//
//   bench_web_bridge [--seconds S] [--rate R[,R...]] [--domain D] [--devre PATH]
//
// Target (issue: the console): at least 20,000 messages/s to one client with p99 under 5 ms.

#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <mutex>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "devre/runtime/bus.h"
#include "devre/runtime/dds.h"
#include "devre/runtime/raw.h"
#include "scheduled_writer.h"

namespace {

using namespace std::chrono_literals;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

std::int64_t read_i64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return static_cast<std::int64_t>(v);
}

struct Latencies {
  std::mutex m;
  std::vector<double> ms;
  std::atomic<std::uint64_t> count{0};
  void add(double v) {
    count.fetch_add(1);
    std::lock_guard<std::mutex> l(m);
    ms.push_back(v);
  }
  double percentile(double p) {
    std::lock_guard<std::mutex> l(m);
    if (ms.empty()) return 0;
    std::vector<double> s = ms;
    const auto k = static_cast<std::size_t>(p * static_cast<double>(s.size() - 1));
    std::nth_element(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(k), s.end());
    return s[k];
  }
};

class Bare : public eprosima::fastdds::dds::DataReaderListener {
 public:
  Bare(const devre::Clock& clock, Latencies& lat) : clock_(clock), lat_(lat) {}
  void on_data_available(eprosima::fastdds::dds::DataReader* r) override {
    eprosima::fastdds::dds::SampleInfo info;
    while (r->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || sample_.bytes.size() < 12 || !active.load()) continue;
      lat_.add(static_cast<double>(clock_.now_ns() - read_i64(sample_.bytes.data() + 4)) / 1e6);
    }
  }
  std::atomic<bool> active{false};

 private:
  const devre::Clock& clock_;
  Latencies& lat_;
  devre::RawSample sample_;
};

// devre console as a child process; returns its pid and the port it logged.
pid_t start_console(const std::string& devre, int domain, int* port) {
  int fds[2];
  if (pipe(fds) != 0) return -1;
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], 2);
    close(fds[0]);
    const std::string d = std::to_string(domain);
    execl(devre.c_str(), devre.c_str(), "console", "--port", "0", "--domain", d.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(fds[1]);
  std::string log;
  const std::regex re("console at http://127\\.0\\.0\\.1:(\\d+)/");
  std::smatch m;
  char buf[512];
  while (!std::regex_search(log, m, re)) {
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n <= 0) {
      std::cerr << "bench_web_bridge: devre console did not start:\n" << log;
      return -1;
    }
    log.append(buf, static_cast<std::size_t>(n));
  }
  *port = std::stoi(m[1]);
  // Keep draining its log so that it never blocks on a full pipe.
  std::thread([fd = fds[0]] {
    char b[512];
    while (read(fd, b, sizeof b) > 0) {
    }
    close(fd);
  }).detach();
  return pid;
}

struct Result {
  std::uint64_t published = 0, bare = 0, bridge = 0;
  double seconds = 0, bare_p50 = 0, bare_p99 = 0, ws_p50 = 0, ws_p99 = 0;
};

Result run(const std::string& devre, int domain, double rate, double seconds) {
  Result r;
  int port = 0;
  const pid_t console = start_console(devre, domain, &port);
  if (console < 0) std::exit(1);
  const devre::TopicInfo* info = &devre::topics::kSonar.info;
  devre::Participant p(domain, "bench-web");
  Latencies bare_lat, ws_lat;
  Bare bare(p.clock(), bare_lat);
  auto* t = p.topic(*info, eprosima::fastdds::dds::TypeSupport(new devre::RawPubSubType(std::string(info->type_name))));
  auto* reader = p.subscriber()->create_datareader(t, p.reader_qos(*info), &bare);
  auto* w = devre::bench::scheduled_writer(p, t, *info);

  // The WebSocket client: subscribe to sensors/sonar's channel, measure every message.
  net::io_context ioc;
  websocket::stream<tcp::socket> ws(ioc);
  ws.next_layer().connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)));
  ws.set_option(websocket::stream_base::decorator(
      [](websocket::request_type& req) { req.set(beast::http::field::sec_websocket_protocol, "foxglove.websocket.v1"); }));
  ws.handshake("127.0.0.1", "/");
  std::uint32_t channel = 0;
  beast::flat_buffer buffer;
  while (channel == 0) {
    buffer.consume(buffer.size());
    ws.read(buffer);
    if (!ws.got_text()) continue;
    const auto j = nlohmann::json::parse(beast::buffers_to_string(buffer.data()));
    if (j.value("op", "") != "advertise") continue;
    for (const auto& c : j["channels"]) {
      if (c["topic"] == std::string(info->name)) channel = c["id"];
    }
  }
  ws.write(net::buffer(nlohmann::json{{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", channel}}}}}.dump()));
  std::atomic<bool> measuring{false}, done{false};
  std::thread client([&] {
    beast::flat_buffer b;
    std::vector<std::uint8_t> bytes;
    while (!done.load()) {
      b.consume(b.size());
      beast::error_code ec;
      ws.read(b, ec);
      if (ec) break;
      if (ws.got_text() || !measuring.load()) continue;
      const auto data = b.data();
      bytes.resize(net::buffer_size(data));
      net::buffer_copy(net::buffer(bytes), data);
      if (bytes.size() < 13 + 12 || bytes[0] != 0x01) continue;
      ws_lat.add(static_cast<double>(p.clock().now_ns() - read_i64(bytes.data() + 13 + 4)) / 1e6);
    }
  });

  // Matched both ways (the bare reader and the bridge), then the bridge's side of the match.
  devre::bench::wait_matched(w, 2, 15s);

  devre::RawSample s;
  s.bytes = devre::bench::payload(100, 0, 0);
  measuring = true;
  bare.active = true;
  const auto o = devre::bench::offer(w, s, p.clock(), rate, seconds, std::chrono::microseconds(500));
  r.seconds = o.seconds;
  std::this_thread::sleep_for(1s);  // the last ones in flight
  measuring = false;
  bare.active = false;
  r.published = o.sent;
  r.bare = bare_lat.count.load();
  r.bridge = ws_lat.count.load();
  r.bare_p50 = bare_lat.percentile(0.5);
  r.bare_p99 = bare_lat.percentile(0.99);
  r.ws_p50 = ws_lat.percentile(0.5);
  r.ws_p99 = ws_lat.percentile(0.99);
  done = true;
  kill(console, SIGINT);
  int status = 0;
  waitpid(console, &status, 0);  // closes the socket: the client's read ends
  client.join();
  p.subscriber()->delete_datareader(reader);
  p.publisher()->delete_datawriter(w);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 5;
  std::string rates = "20000,40000";
  int domain = 97;
  std::string devre = DEVRE_EXECUTABLE;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--seconds") seconds = std::stod(argv[i + 1]);
    else if (a == "--rate") rates = argv[i + 1];
    else if (a == "--domain") domain = std::stoi(argv[i + 1]);
    else if (a == "--devre") devre = argv[i + 1];
    else {
      std::cerr << "usage: bench_web_bridge [--seconds S] [--rate R[,R...]] [--domain D] [--devre PATH]\n";
      return 2;
    }
  }
  if (argc % 2 == 0) {
    std::cerr << "usage: bench_web_bridge [--seconds S] [--rate R[,R...]] [--domain D] [--devre PATH]\n";
    return 2;
  }
  std::printf("%-10s %10s %10s %10s %12s %16s %16s\n", "rate/s", "published", "bare DDS", "bridge", "bridge msg/s",
              "bare p50/p99 ms", "bridge p50/p99 ms");
  std::size_t pos = 0;
  while (pos < rates.size()) {
    const auto comma = std::min(rates.find(',', pos), rates.size());
    const double rate = std::stod(rates.substr(pos, comma - pos));
    pos = comma + 1;
    const Result r = run(devre, domain, rate, seconds);
    std::printf("%-10.0f %10llu %10llu %10llu %12.0f %7.2f / %6.2f %7.2f / %6.2f\n", rate,
                static_cast<unsigned long long>(r.published), static_cast<unsigned long long>(r.bare),
                static_cast<unsigned long long>(r.bridge), static_cast<double>(r.bridge) / r.seconds, r.bare_p50,
                r.bare_p99, r.ws_p50, r.ws_p99);
    std::fflush(stdout);
  }
  return 0;
}
