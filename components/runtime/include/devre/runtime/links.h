#pragma once
// The links between a lab's sites, and their faults (a site's link `lost` or `delayed`,
// faults/faults.h) on the bus. Every reader of a participant hosted on a site asks the run's one
// LinkFilter about each sample as it arrives: a sample written on another site (its header's
// source_id is a component the scenario deploys there) crosses a link, and a fault of either
// site's link drops it or holds it until its stamp + the delay. The site is the scenario's
// placement, not the process: a lab scenario run in one process (`devre run`, lockstep included)
// has the same links as one spread over three machines, and a lockstep run stays deterministic
// (the sample's stamp decides, and a dropped sample still counts as arrived for the lockstep).
//
// Outside every link fault: the lockstep's own traffic (sim/clock, system/lockstep) and the
// fault lists themselves (system/faults), which end the fault; and the samples of participants
// no site hosts (`devre pub`, `devre fault`), which are the lab's operator, not its links.

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "faults/faults.h"
#include "system.h"

namespace eprosima::fastdds::dds {
class DataReaderListener;
}  // namespace eprosima::fastdds::dds

namespace devre {

class Scenario;

class LinkFilter final {
 public:
  // `site_of`: component instance -> its site; `faults`: the scenario's link faults (scenario
  // times).
  LinkFilter(std::map<std::string, std::string, std::less<>> site_of, std::vector<faults::Fault> faults);
  ~LinkFilter();
  // The scenario's sites and link faults; nullptr for a scenario with fewer than two sites (no links).
  static std::shared_ptr<LinkFilter> of(const Scenario& scenario);

  // The site that hosts `component` ("" if none does).
  std::string_view site_of(std::string_view component) const;
  // A sample of `topic` written by `source_id`, stamped `stamp_ns` on a clock whose scenario time
  // 0 is `epoch_ns`, read on `reader_site`. Counts what it drops and delays.
  faults::LinkFaults::Verdict judge(std::string_view topic, std::string_view source_id, std::string_view reader_site,
                                    std::int64_t stamp_ns, std::int64_t epoch_ns);
  // A list from system/faults: the newest (by stamp) sets the link faults. True if they changed.
  bool follow(const system::FaultList& list);
  std::vector<faults::Fault> faults() const;
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  std::uint64_t delayed() const { return delayed_.load(std::memory_order_relaxed); }

  // The listener of a system/faults reader (ComponentHost makes one per process): follow()s
  // every list that arrives.
  eprosima::fastdds::dds::DataReaderListener* listener();

 private:
  class Listener;
  std::unique_ptr<Listener> listener_;
  const std::map<std::string, std::string, std::less<>> site_of_;
  mutable std::mutex mutex_;
  faults::LinkFaults faults_;
  std::int64_t newest_stamp_ns_;
  std::atomic<bool> any_{false};
  std::atomic<std::uint64_t> dropped_{0}, delayed_{0};
};

}  // namespace devre
