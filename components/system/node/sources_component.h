#pragma once
// sources: keeper of the source selection (system/sources, latched).
//   writes  system/sources: the scenario's selection at activation, and every newer selection
//           another writer (the console, `devre source`) publishes, so that a late joiner
//           always finds the one in force with this long-lived writer;
//           system/faults: the scenario's faults at activation, and every newer list (`devre
//           fault`) likewise
//   reads   system/sources, system/faults
//   params  rate_hz   loop rate [Hz], default 10
//           schedule  [{at_s, set: {DEVICE: real | virtual | off}}]: changes of the selection at
//                     times from the start, in order (fault injection: a sensor falls silent at 20 s)
// Added by the scenario loader to every scenario with sensors or actuators (declare it under
// components: to give it parameters).

#include <string>
#include <utility>
#include <vector>

#include "devre/runtime/node.h"
#include "devre/runtime/sources.h"

namespace devre {

class SourcesComponent final : public Component {
  DEVRE_NODE_HOOKS;

 private:
  system::SourceSelection current_;
  std::int64_t current_stamp_ns_ = 0;
  Writer<system::SourceSelection> writer_;
  Reader<system::SourceSelection> reader_;
  struct Change {
    std::int64_t at_ns = 0;
    std::vector<std::pair<std::string, system::SourceMode>> set;
  };
  std::vector<Change> schedule_;
  system::FaultList faults_;
  std::int64_t faults_stamp_ns_ = 0;
  Writer<system::FaultList> faults_writer_;
  Reader<system::FaultList> faults_reader_;
  std::size_t next_ = 0;
  std::int64_t start_ns_ = 0;
};

}  // namespace devre
