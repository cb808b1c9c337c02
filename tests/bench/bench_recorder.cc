// bench_recorder: does the recorder keep up with the bus? A publisher process writes raw samples
// on one topic at a fixed rate; in the same run a bare subscriber (this process: take and count,
// nothing else) and `devre record` (its own process) receive them. Reported per load: messages
// published, received by the bare subscriber, written by the recorder (read back from its file),
// the recorder's share of the bare subscriber's count (target >= 95%), MB/s and messages/s
// written, and the recorder's CPU.
//
//   bench_recorder [--seconds S] [--domain D] [--devre PATH] [--compression zstd|lz4|none]
//
// Loads: 100-byte samples at 50,000/s on sensors/sonar (the sensor profile: best effort), and
// 1 MiB samples at 100/s (100 MB/s) on map/local (the state profile).

#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "devre/runtime/bus.h"
#include "devre/runtime/dds.h"
#include "devre/runtime/shm.h"
#include "recorder/mcap.h"
#include "scheduled_writer.h"

namespace {

using namespace std::chrono_literals;
using devre::Participant;

using devre::bench::payload;

int publish(const std::string& topic_name, std::size_t size, double rate_hz, double seconds, int domain) {
  const devre::TopicInfo* info = devre::topics::find(topic_name);
  Participant p(domain, "bench-publisher");
  auto* t = p.topic(*info, eprosima::fastdds::dds::TypeSupport(new devre::RawPubSubType(std::string(info->type_name), 2 << 20)));
  auto* w = devre::bench::scheduled_writer(p, t, *info);
  if (w == nullptr) return 1;
  devre::bench::wait_matched(w, 2, 10s);  // the bare subscriber and the recorder
  devre::RawSample s;
  s.bytes = payload(size, 0, 0);
  // Bursts every millisecond (or every 0.2 ms at low rates).
  const auto o = devre::bench::offer(w, s, p.clock(), rate_hz, seconds, std::chrono::microseconds(rate_hz > 2000 ? 1000 : 200));
  w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
  std::printf("%llu %.6f\n", static_cast<unsigned long long>(o.sent), o.seconds);
  return 0;
}

class Counter : public eprosima::fastdds::dds::DataReaderListener {
 public:
  void on_data_available(eprosima::fastdds::dds::DataReader* r) override {
    eprosima::fastdds::dds::SampleInfo info;
    while (r->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        count.fetch_add(1);
        bytes.fetch_add(sample_.bytes.size());
      }
    }
  }
  std::atomic<std::uint64_t> count{0}, bytes{0};

 private:
  devre::RawSample sample_;
};

struct Run {
  std::uint64_t published = 0, bare = 0, written = 0, written_bytes = 0;
  double seconds = 0, recorder_cpu_s = 0;
};

Run run_load(const std::string& self, const std::string& devre, const std::string& topic, std::size_t size,
             double rate, double seconds, int domain, const std::string& compression) {
  Run r;
  const devre::TopicInfo* info = devre::topics::find(topic);
  Participant bare(domain, "bench-bare");
  Counter counter;
  auto* t = bare.topic(*info, eprosima::fastdds::dds::TypeSupport(new devre::RawPubSubType(std::string(info->type_name))));
  auto* reader = bare.subscriber()->create_datareader(t, bare.reader_qos(*info), &counter);
  const std::string file = (std::filesystem::temp_directory_path() / ("bench_recorder_" + std::to_string(::getpid()) + ".mcap")).string();
  // The recorder.
  const pid_t rec = fork();
  if (rec == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 2);
    execl(devre.c_str(), devre.c_str(), "record", "-o", file.c_str(), "--topics", topic.c_str(), "--domain",
          std::to_string(domain).c_str(), "--compression", compression.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // The publisher, printing how many it sent.
  int pipefd[2];
  if (pipe(pipefd) != 0) return r;
  const pid_t pub = fork();
  if (pub == 0) {
    ::dup2(pipefd[1], 1);
    ::close(pipefd[0]);
    execl(self.c_str(), self.c_str(), "--publish", topic.c_str(), std::to_string(size).c_str(), std::to_string(rate).c_str(),
          std::to_string(seconds).c_str(), std::to_string(domain).c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  ::close(pipefd[1]);
  const auto t0 = std::chrono::steady_clock::now();
  char buf[64] = {0};
  const ssize_t n = ::read(pipefd[0], buf, sizeof buf - 1);
  ::close(pipefd[0]);
  int status = 0;
  waitpid(pub, &status, 0);
  (void)t0;
  char* end = nullptr;
  r.published = n > 0 ? std::strtoull(buf, &end, 10) : 0;
  r.seconds = n > 0 ? std::strtod(end, nullptr) : 0.0;  // the publishing window
  std::this_thread::sleep_for(1s);  // what is in flight lands
  r.bare = counter.count.load();
  kill(rec, SIGINT);
  struct rusage ru {};
  wait4(rec, &status, 0, &ru);
  r.recorder_cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                     static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
  devre::mcap::Reader::Callbacks cb;
  cb.on_message = [&](const devre::mcap::Message& m) {
    ++r.written;
    r.written_bytes += m.size;
  };
  try {
    devre::mcap::Reader::scan(file, cb);
  } catch (const std::exception& e) {
    std::cerr << "bench_recorder: " << e.what() << '\n';
  }
  std::filesystem::remove(file);
  bare.subscriber()->delete_datareader(reader);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 7 && std::string(argv[1]) == "--publish") {
    devre::clean_stale_shm();
    return publish(argv[2], std::stoul(argv[3]), std::stod(argv[4]), std::stod(argv[5]), std::stoi(argv[6]));
  }
  double seconds = 5;
  int domain = 90;
  std::string devre = DEVRE_EXECUTABLE;
  std::string compression = "zstd";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--seconds") seconds = std::stod(argv[i + 1]);
    else if (a == "--domain") domain = std::stoi(argv[i + 1]);
    else if (a == "--devre") devre = argv[i + 1];
    else if (a == "--compression") compression = argv[i + 1];
    else {
      std::cerr << "usage: bench_recorder [--seconds S] [--domain D] [--devre PATH] [--compression zstd|lz4|none]\n";
      return 2;
    }
  }
  if (argc > 1 && (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help")) {
    std::cout << "usage: bench_recorder [--seconds S] [--domain D] [--devre PATH] [--compression zstd|lz4|none]\n";
    return 0;
  }
  devre::clean_stale_shm();
  const std::string self = std::filesystem::canonical("/proc/self/exe").string();
  struct Load {
    const char* name;
    std::string topic;
    std::size_t size;
    double rate;
  };
  const Load loads[] = {
      {"100 B x 50,000/s", std::string(devre::topics::kSonar.info.name), 100, 50000},
      {"1 MiB x 100/s", std::string(devre::topics::kLocalMap.info.name), 1 << 20, 100},
  };
  std::printf("%-18s %10s %10s %10s %8s %10s %10s %8s\n", "load", "published", "bare", "recorded", "share", "msg/s",
              "MB/s", "CPU");
  int rc = 0;
  for (const auto& l : loads) {
    const Run r = run_load(self, devre, l.topic, l.size, l.rate, seconds, domain, compression);
    const double share = r.bare > 0 ? static_cast<double>(r.written) / static_cast<double>(r.bare) : 0.0;
    std::printf("%-18s %10llu %10llu %10llu %7.1f%% %10.0f %10.1f %7.0f%%\n", l.name,
                static_cast<unsigned long long>(r.published), static_cast<unsigned long long>(r.bare),
                static_cast<unsigned long long>(r.written), 100 * share, r.written / r.seconds,
                r.written_bytes / r.seconds / 1e6, 100 * r.recorder_cpu_s / r.seconds);
    if (share < 0.95) rc = 1;
  }
  return rc;
}
