// bench_fleet_naming: what a fleet's naming costs on DDS (docs/ARCHITECTURE.md, "A fleet"). For
// 1, 2 and 3 vehicles, each a stack of 8 participants (one writer of one topic each, readers of
// the next three, as a vehicle's components), and one participant that reads every topic of every
// vehicle (a recorder): the time from creating the first participant to every writer matched with
// all its readers. Two ways of keeping the vehicles apart, measured alternately in one run:
//   prefix     each vehicle's topics named alpha/nav/state, bravo/nav/state (DEVRE's way)
//   partition  one topic per name, each vehicle's publisher and subscriber in its own partition;
//              the recorder's subscriber in partition "*"
// Prints the median of `--runs` (default 5) per vehicle count and way.
//
//   bench_fleet_naming [--runs N] [--domain D]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "devre/runtime/dds.h"
#include "devre/runtime/bus.h"

namespace {

using namespace std::chrono_literals;
using namespace eprosima::fastdds::dds;
using devre::Participant;
using devre::TopicInfo;

const std::vector<const TopicInfo*>& stack_topics() {
  using namespace devre::topics;
  static const std::vector<const TopicInfo*> t{&kNavState.info,     &kSimState.info,        &kSetpoint.info,
                                               &kCompass.info,      &kDepthPressure.info,   &kThrusterCommand.info,
                                               &kMissionStatus.info, &kBehaviorStatus.info};
  return t;
}

struct Endpoints {
  std::unique_ptr<Participant> p;
  std::vector<DataWriter*> writers;
  std::vector<std::size_t> expected;  // readers each writer must match
};

TypeSupport type_of(const TopicInfo& info) {
  return TypeSupport(new devre::RawPubSubType(std::string(info.type_name)));
}

// One run: `vehicles` stacks and the recorder; seconds until every writer matched.
double run(int vehicles, bool partition, int domain) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<Endpoints> all;
  const auto& topics = stack_topics();
  const int n = static_cast<int>(topics.size());
  for (int v = 0; v < vehicles; ++v) {
    const std::string vehicle = "v" + std::to_string(v);
    for (int k = 0; k < n; ++k) {
      Endpoints e;
      e.p = std::make_unique<Participant>(domain, vehicle + "/c" + std::to_string(k));
      Publisher* pub = e.p->publisher();
      Subscriber* sub = e.p->subscriber();
      if (partition) {
        PublisherQos pq;
        pq.partition().push_back(vehicle.c_str());
        pub = e.p->dds()->create_publisher(pq);
        SubscriberQos sq;
        sq.partition().push_back(vehicle.c_str());
        sub = e.p->dds()->create_subscriber(sq);
      }
      const auto topic_of = [&](const TopicInfo& declared) {
        const TopicInfo info = partition ? declared : devre::topics::of_vehicle(declared, vehicle);
        return e.p->topic(info, type_of(info));
      };
      const TopicInfo& own = *topics[k];
      e.writers.push_back(pub->create_datawriter(topic_of(own), e.p->writer_qos(own)));
      e.expected.push_back(3 + 1);  // three of its vehicle's components and the recorder
      for (int r = 1; r <= 3; ++r) {
        const TopicInfo& in = *topics[(k - r + n) % n];  // the three before it: each writer has three readers
        sub->create_datareader(topic_of(in), e.p->reader_qos(in));
      }
      all.push_back(std::move(e));
    }
  }
  Endpoints rec;
  rec.p = std::make_unique<Participant>(domain, "recorder");
  Subscriber* sub = rec.p->subscriber();
  if (partition) {
    SubscriberQos sq;
    sq.partition().push_back("*");
    sub = rec.p->dds()->create_subscriber(sq);
  }
  for (const TopicInfo* t : topics) {
    if (partition) {
      sub->create_datareader(rec.p->topic(*t, type_of(*t)), rec.p->reader_qos(*t));
    } else {
      for (int v = 0; v < vehicles; ++v) {
        const TopicInfo info = devre::topics::of_vehicle(*t, "v" + std::to_string(v));
        sub->create_datareader(rec.p->topic(info, type_of(info)), rec.p->reader_qos(info));
      }
    }
  }
  // Every writer matched with its readers.
  const auto deadline = start + 60s;
  for (;;) {
    bool done = true;
    for (const auto& e : all) {
      for (std::size_t i = 0; i < e.writers.size() && done; ++i) {
        PublicationMatchedStatus st;
        e.writers[i]->get_publication_matched_status(st);
        done = static_cast<std::size_t>(st.current_count) >= e.expected[i];
      }
      if (!done) break;
    }
    if (done) break;
    if (std::chrono::steady_clock::now() > deadline) {
      std::fprintf(stderr, "bench_fleet_naming: not matched in 60 s\n");
      std::exit(1);
    }
    std::this_thread::sleep_for(1ms);
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 5, domain = 150;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0) {
      std::printf("usage: bench_fleet_naming [--runs N] [--domain D]\n"
                  "time until every writer of 1, 2 and 3 vehicle stacks (8 participants each) and a recorder\n"
                  "matched, vehicles kept apart by topic prefix or by partition (median of N runs each)\n");
      return 0;
    }
    if (std::strcmp(argv[i], "--runs") == 0 && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
    else if (std::strcmp(argv[i], "--domain") == 0 && i + 1 < argc) domain = std::atoi(argv[++i]);
  }
  std::printf("vehicles  participants  prefix [s]  partition [s]   (median of %d, alternating)\n", runs);
  for (int vehicles = 1; vehicles <= 3; ++vehicles) {
    std::vector<double> prefix, partition;
    for (int r = 0; r < runs; ++r) {
      prefix.push_back(run(vehicles, false, domain + (2 * r) % 20));
      partition.push_back(run(vehicles, true, domain + (2 * r + 1) % 20));
    }
    std::printf("%8d  %12d  %10.3f  %13.3f\n", vehicles, vehicles * 8 + 1, median(prefix), median(partition));
  }
  return 0;
}
