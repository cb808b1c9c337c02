#pragma once
// replay: publishes a recording's samples again (replay.h), marked SOURCE_REPLAY.
//
// Two uses:
//   - a device's `source: replay` in a scenario (sensors: {depth: {source: replay, file: ...}}):
//     the instance is hosted by this component, which plays only that device's samples (header
//     source_id = the instance name) while the other devices stay real or virtual;
//   - an instance of its own under components:, playing every topic `topics` matches.
//
//   reads   the MCAP file (at configure time: a damaged file is a configuration error)
//   writes  the recorded topics
//   params  file       the recording, relative to the scenario's directory (required)
//           topics     regular expression on the recorded topic names (default: every topic;
//                      for a device: sensors/.* and actuators/.*)
//           exclude    regular expression of topics never played (default: sim/clock,
//                      system/lockstep, system/health: the playing run has its own)
//           remap      {recorded topic: topic to publish on} (same type)
//           start_s, end_s  the part to play, from the recording's first message [s]
//           rate_hz    publishing steps [Hz] (default 100): a message plays at the first step at
//                      or after its time, exactly on time in lockstep when its time is a
//                      multiple of 1/rate_hz
//           loop       start again at the end (real time only; default false)

#include <memory>

#include "devre/runtime/node.h"
#include "replay.h"

namespace devre {

class ReplayComponent final : public Component {
  DEVRE_NODE_HOOKS;
  void shutdown() override;

 private:
  bool loop_ = false;
  bool started_ = false;
  std::string name_;
  recorder::ReplayData data_;
  std::unique_ptr<recorder::Replayer> replayer_;
};

}  // namespace devre
