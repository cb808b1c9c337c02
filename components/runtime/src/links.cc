#include "devre/runtime/links.h"

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "devre/runtime/log.h"

#include <limits>
#include <set>

#include "devre/runtime/scenario.h"
#include "devre/runtime/scenario_faults.h"
#include "devre/runtime/topics.h"

namespace devre {

class LinkFilter::Listener final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit Listener(LinkFilter& links) : links_(links) {}
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    system::FaultList list;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&list, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) links_.follow(list);
    }
  }

 private:
  LinkFilter& links_;
};

LinkFilter::LinkFilter(std::map<std::string, std::string, std::less<>> site_of, std::vector<faults::Fault> faults)
    : listener_(std::make_unique<Listener>(*this)),
      site_of_(std::move(site_of)),
      faults_(std::move(faults)),
      newest_stamp_ns_(std::numeric_limits<std::int64_t>::min()) {
  any_.store(!faults_.empty());
}

std::shared_ptr<LinkFilter> LinkFilter::of(const Scenario& scenario) {
  if (scenario.sites().size() < 2) return nullptr;
  std::map<std::string, std::string, std::less<>> site_of;
  std::set<std::string> sites;
  for (const auto& s : scenario.sites()) {
    sites.insert(s.name);
    for (const auto& c : s.components) site_of[c] = s.name;
  }
  std::vector<faults::Fault> mine;
  if (const auto list = scenario.root().find("faults")) {
    for (auto& f : faults::read_faults(*list, faults::scenario_devices(scenario))) {
      if (sites.count(f.device) != 0) mine.push_back(std::move(f));
    }
  }
  return std::make_shared<LinkFilter>(std::move(site_of), std::move(mine));
}

std::string_view LinkFilter::site_of(std::string_view component) const {
  const auto it = site_of_.find(component);
  return it == site_of_.end() ? std::string_view() : std::string_view(it->second);
}

faults::LinkFaults::Verdict LinkFilter::judge(std::string_view topic, std::string_view source_id,
                                              std::string_view reader_site, std::int64_t stamp_ns,
                                              std::int64_t epoch_ns) {
  if (!any_.load(std::memory_order_acquire)) return {};
  if (topic == topics::kSimClock.info.name || topic == topics::kLockstep.info.name || topic == topics::kFaults.info.name) {
    return {};
  }
  faults::LinkFaults::Verdict v;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    v = faults_.judge(site_of(source_id), reader_site, stamp_ns - epoch_ns);
  }
  v.fault = nullptr;  // the list may change once the lock is gone
  if (v.drop) dropped_.fetch_add(1, std::memory_order_relaxed);
  if (v.due_ns != 0) {
    v.due_ns += epoch_ns;
    delayed_.fetch_add(1, std::memory_order_relaxed);
  }
  return v;
}

bool LinkFilter::follow(const system::FaultList& list) {
  std::set<std::string, std::less<>> sites;
  for (const auto& [c, s] : site_of_) sites.insert(s);
  std::vector<faults::Fault> next;
  for (const auto& e : list.faults()) {
    if (sites.count(e.device()) == 0) continue;
    faults::Fault f;
    f.device = e.device();
    const auto kind = faults::parse_kind(e.kind());
    std::string why = kind ? "" : "unknown kind '" + e.kind() + "'";
    if (kind) {
      f.kind = *kind;
      f.start_ns = e.start_ns();
      f.end_ns = e.end_ns();
      f.value = e.value();
      f.thruster = e.thruster();
      why = faults::refusal(f, faults::Device::kLink);
    }
    if (!why.empty()) {
      spdlog::warn("links: refused {}: {}", kind ? faults::describe(f) : e.device() + " " + e.kind(), why);
      continue;
    }
    next.push_back(std::move(f));
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (list.header().stamp_ns() <= newest_stamp_ns_) return false;  // the newest list is in force
  newest_stamp_ns_ = list.header().stamp_ns();
  if (next == faults_.faults()) return false;
  std::string now;
  for (const auto& f : next) now += (now.empty() ? "" : "; ") + faults::describe(f);
  spdlog::info("links: faults now {} ({})", now.empty() ? "none" : now,
               list.change().empty() ? list.header().source_id() : list.change());
  faults_ = faults::LinkFaults(std::move(next));
  any_.store(!faults_.empty(), std::memory_order_release);
  return true;
}

std::vector<faults::Fault> LinkFilter::faults() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return faults_.faults();
}

LinkFilter::~LinkFilter() = default;

eprosima::fastdds::dds::DataReaderListener* LinkFilter::listener() { return listener_.get(); }

}  // namespace devre
