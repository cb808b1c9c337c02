// devre record and devre replay: the bus to a recording and back.

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <thread>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <mutex>
#include <set>

#include "commands.h"
#include "devre/runtime/security.h"
#include "devre/runtime/host.h"
#include "recorder/mcap.h"
#include "recording.h"
#include "replay.h"

namespace devre::cli {
namespace {

bool tty() { return ::isatty(2) == 1; }

std::string default_record_path() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "devre-%Y%m%d-%H%M%S.mcap", &tm);
  return buf;
}

// SCHED_FIFO at `priority` for this thread and every thread it creates from now on (the
// middleware's receive threads among them): timing to a fraction of a millisecond on a loaded
// machine. Needs root or CAP_SYS_NICE; without, a warning and the normal scheduler.
void realtime_priority(int priority, const char* cmd) {
  if (priority <= 0) return;
  sched_param p{};
  p.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
  if (rc != 0) std::cerr << "devre " << cmd << ": warning: no real-time priority (" << std::strerror(rc) << ")\n";
}

void progress(const std::string& text) {
  if (tty()) std::cerr << "\r\033[K" << text << std::flush;
}

// Topics that writers announce beyond the declared ones (a fleet's vehicles', and topics outside
// the contract): recorded too (when the filters take them).
class DiscoveredTopics final : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
    const std::string topic = info.info.topicName().to_string();
    if (topics::find(topic) != nullptr) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (seen_.insert(topic).second) pending_.emplace_back(topic, info.info.typeName().to_string());
  }
  std::vector<std::pair<std::string, std::string>> take() {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::exchange(pending_, {});
  }

 private:
  std::mutex mutex_;
  std::set<std::string> seen_;
  std::vector<std::pair<std::string, std::string>> pending_;
};

}  // namespace

Action add_record(CLI::App& app) {
  struct Options {
    std::string out, topics = ".*", exclude = std::string(topics::kLockstep.info.name), compression = "zstd";
    double duration_s = 0.0;
    std::size_t chunk_kb = 1024;
    int priority = 0;
    BusOptions bus;
  };
  auto o = std::make_shared<Options>();
  app.add_option("-o,--output", o->out, "the MCAP file (default: devre-DATE-TIME.mcap here)");
  app.add_option("--topics", o->topics, "regular expression: topics to record (default: every topic)");
  app.add_option("--exclude", o->exclude, "regular expression: topics not to record (default: system/lockstep)");
  app.add_option("--duration", o->duration_s, "stop after this many seconds (0 = until Ctrl-C)")->check(CLI::NonNegativeNumber);
  app.add_option("--compression", o->compression, "chunk compression: zstd, lz4 or none")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}));
  app.add_option("--chunk-kb", o->chunk_kb, "chunk size before compression [KiB]")->check(CLI::Range(1, 1 << 20));
  app.add_option("--priority", o->priority, "receive at this SCHED_FIFO priority (1-99; needs root): arrival times to "
                 "the tenth of a millisecond on a loaded machine (chunks are still written at normal priority)")
      ->check(CLI::Range(1, 99));
  o->bus.add_to(app);
  return [o] {
    realtime_priority(o->priority, "record");
    std::vector<const TopicInfo*> chosen;
    std::optional<recorder::TopicChoice> choice;
    try {
      choice.emplace(o->topics, o->exclude);
      chosen = recorder::select_topics(*choice);
    } catch (const PatternError& e) {
      std::cerr << "devre record: " << e.what() << '\n';
      return 2;
    }
    if (chosen.empty()) {
      std::cerr << "devre record: --topics '" << o->topics << "' without --exclude '" << o->exclude << "' matches no topic\n";
      return 2;
    }
    recorder::RecordOptions ro;
    ro.path = o->out.empty() ? default_record_path() : o->out;
    ro.compression = *mcap::parse_compression(o->compression);
    ro.chunk_bytes = o->chunk_kb << 10;
    DiscoveredTopics discovered;
    const auto tool = o->bus.tool_session("devre-record", security::kObserver, &discovered);
    if (!tool) return 2;
    Participant& p = tool->participant();
    Wakeup& wakeup = tool->wakeup();
    recorder::Recording rec(p, chosen, &wakeup);
    // The middleware's threads (created with the participant) keep the real-time priority: they
    // stamp arrivals. This thread compresses and writes chunks: at that priority it would take a
    // core from anything below it (a replay on the same machine) for milliseconds at a time.
    if (o->priority > 0) {
      sched_param normal{};
      pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
    }
    try {
      const auto dir = std::filesystem::path(ro.path).parent_path();
      if (!dir.empty()) std::filesystem::create_directories(dir);
      rec.open(ro);
    } catch (const std::exception& e) {
      std::cerr << "devre record: " << e.what() << '\n';
      return 1;
    }
    std::cerr << "devre record: " << chosen.size() << " topics on domain " << p.domain_id() << " -> " << ro.path
              << (o->duration_s > 0 ? "" : " (Ctrl-C to stop)") << '\n';
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    auto last_progress = t0;
    const auto end = o->duration_s > 0 ? t0 + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(o->duration_s))
                                       : clock::time_point::max();
    int rc = 0;
    while (clock::now() < end) {
      if (StopSignal::wait_for(std::chrono::milliseconds(0)) != 0) break;
      wakeup.wait_until(std::min(end, clock::now() + std::chrono::milliseconds(50)));
      for (const auto& [topic, type] : discovered.take()) {
        if (!(*choice)(topic)) continue;
        const auto named = topics::resolve(topic);
        if (named && named->info.type_name == type) {
          rec.add(topics::find_named(topic), &wakeup);  // a fleet's vehicle's: as the declared ones
          std::cerr << (tty() ? "\r\033[K" : "") << "devre record: also recording " << topic << " (vehicle "
                    << named->vehicle << ")\n";
          continue;
        }
        rec.add_foreign(topic, type, &wakeup);  // said once its reader exists
        std::cerr << (tty() ? "\r\033[K" : "") << "devre record: also recording " << topic << " (" << type
                  << ", outside the topic contract: no schema)\n";
      }
      try {
        rec.poll();
      } catch (const std::exception& e) {
        std::cerr << "\ndevre record: " << e.what() << '\n';
        rc = 1;
        break;
      }
      if (clock::now() - last_progress > std::chrono::milliseconds(500)) {
        last_progress = clock::now();
        std::ostringstream s;
        s << "recording " << std::fixed << std::setprecision(1) << std::chrono::duration<double>(last_progress - t0).count()
          << " s: " << rec.messages() << " messages, " << std::setprecision(2) << rec.bytes() / 1e6 << " MB";
        progress(s.str());
      }
    }
    try {
      rec.close();
    } catch (const std::exception& e) {
      std::cerr << "\ndevre record: " << e.what() << '\n';
      return 1;
    }
    if (tty()) std::cerr << '\n';
    std::cerr << "devre record: " << rec.messages() << " messages (" << std::fixed << std::setprecision(2)
              << rec.bytes() / 1e6 << " MB) in " << ro.path;
    if (rec.inbox_overflow() > 0) std::cerr << "; " << rec.inbox_overflow() << " LOST to a full inbox";
    std::cerr << '\n';
    return rc;
  };
}

Action add_replay(CLI::App& app) {
  struct Options {
    std::string file, clock = "realtime", record, topics = ".*";
    std::string exclude = recorder::default_replay_exclude();
    double rate = 1.0, start_s = 0.0, end_s = -1.0, wait_s = 2.0, rate_hz = 100.0;
    int priority = 0;
    bool loop = false;
    std::vector<std::string> remap;
    BusOptions bus;
  };
  auto o = std::make_shared<Options>();
  app.add_option("file", o->file, "an MCAP recording (devre record, the recorder component)")->required();
  auto* rate = app.add_option("--rate", o->rate, "speed: 2 plays twice as fast (real time)")->check(CLI::PositiveNumber);
  app.add_option("--clock", o->clock,
                 "realtime, or lockstep: play in a lockstep run of its own, as fast as the machine allows (with --record)")
      ->check(CLI::IsMember({"realtime", "lockstep"}))
      ->excludes(rate);
  app.add_flag("--loop", o->loop, "start again at the end (real time)");
  app.add_option("--start", o->start_s, "skip the first seconds of the recording")->check(CLI::NonNegativeNumber);
  app.add_option("--end", o->end_s, "stop at this many seconds from the recording's start")->check(CLI::NonNegativeNumber);
  app.add_option("--topics", o->topics, "regular expression: recorded topics to play (default: all)");
  app.add_option("--exclude", o->exclude,
                 "regular expression: topics not to play (default: the clock, lockstep and health of the recorded run)");
  app.add_option("--remap", o->remap, "FROM:TO: publish recorded topic FROM on TO (same type); repeatable");
  app.add_option("--wait", o->wait_s, "real time: wait this long for readers to match before playing [s]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--record", o->record, "lockstep: record what is played into this file (round-trip checks)");
  app.add_option("--rate-hz", o->rate_hz, "lockstep: publishing steps per second of scenario time")->check(CLI::Range(1.0, 10000.0));
  app.add_option("--priority", o->priority, "real time: publish at this SCHED_FIFO priority (1-99; needs root)")
      ->check(CLI::Range(1, 99));
  o->bus.add_to(app);
  return [o] {
    recorder::ReplayOptions ro;
    // The topics option and the exclusion together, as one expression on the recorded name.
    ro.topics = recorder::replay_topics(o->topics, o->exclude);
    ro.start_s = o->start_s;
    ro.end_s = o->end_s;
    for (const auto& r : o->remap) {
      const auto colon = r.find(':');
      if (colon == std::string::npos || colon == 0 || colon + 1 == r.size()) {
        std::cerr << "devre replay: --remap '" << r << "' is not FROM:TO\n";
        return 2;
      }
      ro.remap[r.substr(0, colon)] = r.substr(colon + 1);
    }
    if (o->clock == "lockstep") {
      if (o->loop) {
        std::cerr << "devre replay: --loop needs the real-time clock\n";
        return 2;
      }
      // A lockstep run of its own: a scenario with the replay component (and a recorder).
      recorder::ReplayData probe;
      try {
        probe = recorder::ReplayData::load(o->file, ro);
      } catch (const std::invalid_argument& e) {  // the options
        std::cerr << "devre replay: " << e.what() << '\n';
        return 2;
      } catch (const std::exception& e) {  // the file
        std::cerr << "devre replay: " << e.what() << '\n';
        return 1;
      }
      const auto dir = std::filesystem::temp_directory_path() / ("devre-replay-" + std::to_string(::getpid()));
      std::filesystem::create_directories(dir);
      const auto yaml = dir / "replay.yaml";
      {
        std::ofstream s(yaml);
        auto quote = [](const std::string& v) {
          std::string q = "'";
          for (char c : v) q += c == '\'' ? std::string("''") : std::string(1, c);
          return q + "'";
        };
        s << "name: replay\ndescription: lockstep replay of " << quote(o->file) << "\n"
          << "clock: {mode: lockstep}\n"
          << "duration_s: " << std::setprecision(12) << probe.duration_s() + 2.0 / o->rate_hz << "\ncomponents:\n"
          << "  replay:\n    file: " << quote(std::filesystem::absolute(o->file).string()) << "\n    topics: " << quote(o->topics) << "\n    exclude: " << quote(o->exclude)
          << "\n    rate_hz: " << o->rate_hz << "\n    start_s: " << o->start_s << "\n";
        if (o->end_s >= 0) s << "    end_s: " << o->end_s << "\n";
        if (!ro.remap.empty()) {
          s << "    remap:\n";
          for (const auto& [from, to] : ro.remap) s << "      " << quote(from) << ": " << quote(to) << "\n";
        }
        if (!o->record.empty()) {
          std::string names;
          for (const auto& [t, n] : probe.per_topic) names += (names.empty() ? "" : "|") + t;
          s << "  recorder:\n    output: " << quote(std::filesystem::absolute(o->record).string()) << "\n    topics: "
            << quote(names) << "\n";
        }
      }
      auto scenario = load_scenario(yaml.string());
      if (!scenario) return 2;
      ClockFlags clock;
      clock.clock = "lockstep";
      const int rc = run_instances(*scenario, {}, scenario->duration_s(), o->bus, clock, "replay");
      std::filesystem::remove_all(dir);
      if (rc == 0) {
        std::cerr << "devre replay: " << probe.messages.size() << " samples (" << probe.duration_s() << " s) in lockstep"
                  << (o->record.empty() ? "" : ", recorded in " + o->record) << '\n';
      }
      return rc;
    }
    recorder::ReplayData data;
    try {
      data = recorder::ReplayData::load(o->file, ro);
    } catch (const std::invalid_argument& e) {
      std::cerr << "devre replay: " << e.what() << '\n';
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "devre replay: " << e.what() << '\n';
      return 1;
    }
    for (const auto& t : data.unknown_topics) std::cerr << "devre replay: skipping " << t << " (not a topic of this build)\n";
    for (const auto& [t, n] : data.reencoded) {
      std::cerr << "devre replay: " << t << ": " << n << " samples recorded with an older contract, encoded again with this build's\n";
    }
    for (const auto& [t, n] : data.undecodable) {
      std::cerr << "devre replay: " << t << ": " << n << " samples of an older contract that do not convert: skipped\n";
    }
    if (data.messages.empty()) {
      std::cerr << "devre replay: nothing to play in " << o->file << " (topics '" << o->topics << "')\n";
      return 1;
    }
    realtime_priority(o->priority, "replay");
    const auto tool = o->bus.tool_session("devre-replay", security::kPlayer);
    if (!tool) return 2;
    Participant& p = tool->participant();
    recorder::Replayer player(p, data, /*tracked=*/false);
    using clock = std::chrono::steady_clock;
    const auto wait_end = clock::now() + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(o->wait_s));
    while (player.min_matched() == 0 && clock::now() < wait_end) {
      if (StopSignal::wait_for(std::chrono::milliseconds(20)) != 0) return 0;
    }
    if (player.min_matched() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(kReaderSideMatch));
    std::cerr << "devre replay: " << data.messages.size() << " samples on " << data.per_topic.size() << " topics, "
              << std::fixed << std::setprecision(1) << data.duration_s() << " s at x" << o->rate << '\n';
    auto last_progress = clock::now();
    do {
      player.start(p.clock().now_ns(), o->rate);
      while (!player.done()) {
        // Sleep to 0.3 ms before the next message, then spin: a sleep overshoots by ~0.1 ms.
        const std::int64_t wait_ns = std::min<std::int64_t>(player.next_due_ns() - p.clock().now_ns(), 100'000'000);
        if (wait_ns > 300'000) std::this_thread::sleep_for(std::chrono::nanoseconds(wait_ns - 300'000));
        while (player.next_due_ns() > p.clock().now_ns() && player.next_due_ns() - p.clock().now_ns() <= 300'000) {
        }
        if (StopSignal::wait_for(std::chrono::milliseconds(0)) != 0) {
          if (tty()) std::cerr << '\n';
          std::cerr << "devre replay: stopped after " << player.position() << " samples\n";
          return 0;
        }
        player.publish_due(p.clock().now_ns());
        if (clock::now() - last_progress > std::chrono::milliseconds(250)) {
          last_progress = clock::now();
          const double frac = static_cast<double>(player.position()) / data.messages.size();
          const int w = 30;
          const int filled = static_cast<int>(frac * w);
          std::ostringstream s;
          s << "[" << std::string(filled, '#') << std::string(w - filled, ' ') << "] " << std::setw(3)
            << static_cast<int>(frac * 100) << "%  " << player.position() << "/" << data.messages.size() << " samples";
          progress(s.str());
        }
      }
    } while (o->loop);
    // Reliable readers get everything before the participant goes.
    player.wait_acknowledged(std::chrono::seconds(2));
    if (tty()) std::cerr << '\n';
    std::cerr << "devre replay: published " << player.published() << " of " << data.messages.size() << " samples\n";
    return player.published() == data.messages.size() ? 0 : 1;
  };
}

}  // namespace devre::cli
