#pragma once
// What the bus benchmarks share: raw samples whose common header parses, a writer that offers a
// load on schedule, and the wait for its readers. Header-only; benchmarks, not tests.
//
// The writer publishes asynchronously: the middleware then packs the samples waiting for a reader
// into one datagram, which a synchronous writer cannot do (it tops out at 31,000-46,000
// samples/s to two readers here, below the loads offered). Its history is deep enough that a
// burst waits for the sending thread instead of overwriting itself.

#include <fastdds/dds/publisher/DataWriter.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <thread>
#include <vector>

#include "devre/runtime/bus.h"
#include "devre/runtime/dds.h"
#include "devre/runtime/raw.h"

namespace devre::bench {

// Writes v little-endian in n bytes at `at`.
inline void put_le(std::vector<std::uint8_t>& b, std::size_t at, std::uint64_t v, int n = 8) {
  for (int i = 0; i < n; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}

// A sample of `size` bytes (at least 40) whose common header parses: CDR little endian, stamp,
// seq, SOURCE_VIRTUAL, source_id "bench".
inline std::vector<std::uint8_t> payload(std::size_t size, std::uint64_t seq, std::int64_t stamp_ns) {
  std::vector<std::uint8_t> b(std::max<std::size_t>(size, 40), 0);
  b[1] = 1;
  put_le(b, 4, static_cast<std::uint64_t>(stamp_ns));
  put_le(b, 12, seq);
  put_le(b, 20, 1, 4);  // SOURCE_VIRTUAL
  put_le(b, 24, 6, 4);  // "bench" + NUL
  std::memcpy(b.data() + 28, "bench", 6);
  return b;
}

// The topic's profile, asynchronous, keep-last 5000.
inline eprosima::fastdds::dds::DataWriter* scheduled_writer(Participant& p, eprosima::fastdds::dds::Topic* topic,
                                                            const TopicInfo& info) {
  auto qos = p.writer_qos(info);
  qos.publish_mode().kind = eprosima::fastdds::dds::ASYNCHRONOUS_PUBLISH_MODE;
  qos.history().kind = eprosima::fastdds::dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 5000;
  qos.resource_limits().max_samples = 5000;
  qos.resource_limits().max_samples_per_instance = 5000;
  return p.publisher()->create_datawriter(topic, qos);
}

// Until `readers` readers have matched (or the timeout), then 0.5 s for the readers' side.
inline void wait_matched(eprosima::fastdds::dds::DataWriter* w, int readers, std::chrono::seconds timeout) {
  eprosima::fastdds::dds::PublicationMatchedStatus st;
  const auto end = std::chrono::steady_clock::now() + timeout;
  do {
    w->get_publication_matched_status(st);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  } while (st.current_count < readers && std::chrono::steady_clock::now() < end);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
}

struct Offered {
  std::uint64_t sent = 0;
  double seconds = 0;  // the window the samples went out in
};

// rate_hz x seconds samples, on schedule: every pause the samples due by then go out in a burst,
// each with the clock's stamp at its write and its own sequence number (from 1).
inline Offered offer(eprosima::fastdds::dds::DataWriter* w, RawSample& s, const Clock& clock, double rate_hz,
                     double seconds, std::chrono::microseconds pause) {
  Offered o;
  const auto t0 = std::chrono::steady_clock::now();
  const auto total = static_cast<std::uint64_t>(rate_hz * seconds);
  while (o.sent < total) {
    const auto due =
        static_cast<std::uint64_t>(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() * rate_hz) + 1;
    while (o.sent < std::min(due, total)) {
      ++o.sent;
      put_le(s.bytes, 4, static_cast<std::uint64_t>(clock.now_ns()));
      put_le(s.bytes, 12, o.sent);
      w->write(&s);
    }
    std::this_thread::sleep_for(pause);
  }
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return o;
}

}  // namespace devre::bench
