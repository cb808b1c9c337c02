#pragma once
// recorder: records DDS topics into an MCAP file (recording.h), as part of a scenario or a site
// (the surface computer in a lab).
//
//   reads   every topic that `topics` matches and `exclude` does not (raw, never deserialised);
//           system/recorder (start / stop commands: the console's logging switch)
//   writes  the MCAP file; its progress in system/health (samples in, errors)
//   params  output        file, default out/<scenario>/<instance>.mcap; a start command may
//                         name another
//           topics        regular expression, default ".*"
//           exclude       regular expression, default "" (nothing)
//           compression   zstd (default), lz4 or none
//           chunk_kb      chunk size before compression [KiB], default 1024
//           record        start at once (default true) or wait for a command
//           rate_hz       how often the inboxes are drained [Hz], default 10 (log times come
//                         from each sample's arrival, not from this; a lockstep run waits for
//                         every site due at a tick, so a recorder due less often costs less)

#include <filesystem>
#include <memory>
#include <optional>

#include "devre/runtime/node.h"
#include "recording.h"

namespace devre {

class RecorderComponent final : public Component {
  DEVRE_NODE_HOOKS;
  void deactivate(Context& ctx) override;
  void shutdown() override;

 private:
  void start(Context& ctx, const std::string& path);
  void stop(Context& ctx);

  std::string name_;
  recorder::RecordOptions options_;
  bool record_at_start_ = true;
  bool started_once_ = false;
  std::vector<const TopicInfo*> topics_;
  std::unique_ptr<recorder::Recording> recording_;
  Reader<system::RecorderCommand> command_in_;
  std::int64_t newest_command_ns_ = INT64_MIN;
};

}  // namespace devre
