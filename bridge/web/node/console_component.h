#pragma once
// console: the web bridge. Every topic of the contract goes to browsers and Foxglove-compatible
// tools over the Foxglove WebSocket protocol (web/protocol.h), as CDR with its `omgidl` schema;
// clients with the right to publish send commands back. The same port serves the console's page
// (bridge/web/console/, bundled into the build tree) and /api/scenario, /api/world.
//
//   reads   every topic that `topics` matches (raw, never deserialised)
//   writes  what clients publish, on the topics `publish` matches, each sample's header
//           rewritten (scenario stamp, this writer's sequence, source_id = the instance)
//   params  port          TCP port, default 8765; 0 = any free one (logged)
//           listen        address, default 127.0.0.1 (this machine only)
//           token         required to publish; default $DEVRE_CONSOLE_TOKEN; listening on another
//                         address than loopback without one makes one up and logs it
//           topics        regular expression of the topics offered, default ".*"
//           publish       regular expression of the topics clients may publish, default the
//                         operator's: hmi/*, control/behaviors, mission/request, system/sources,
//                         system/recorder, safety/request
//           www           directory of the page, default share/devre/console beside bin/devre
//           max_frame_kb  largest message a client may send [KiB], default 1024
//           rate_hz       forwarding loop [Hz], default 100 (a reader's sample wakes it sooner)
//
// A client's bad input (malformed JSON, an unknown op, a frame over the limit, data on a channel
// it never advertised, a publish without the token, a payload that does not decode) gets a
// status message (or, for a frame over the limit, a close), is counted in this component's
// health under `websocket`, and the bridge goes on serving everyone.

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "devre/runtime/node.h"
#include "devre/runtime/introspect.h"
#include "devre/runtime/pattern.h"
#include "devre/runtime/raw.h"
#include "web/protocol.h"
#include "web/server.h"

namespace devre {

class ConsoleComponent final : public Component, private web::ServerHandler {
  DEVRE_NODE_HOOKS;
  // The health topic label of a client's bad input.
  static constexpr const char* kClientInput = "websocket";

  void deactivate(Context& ctx) override;
  void shutdown() override;

 private:
  // ServerHandler: on the server's I/O thread; queued for step().
  void on_open(web::ConnectionId id, const std::string& target, const std::string& remote) override;
  void on_text(web::ConnectionId id, std::string text) override;
  void on_binary(web::ConnectionId id, std::vector<std::uint8_t> data) override;
  void on_close(web::ConnectionId id, Close how, const std::string& why) override;
  std::optional<web::HttpResponse> on_api(const std::string& target) override;

  bool may_publish(const std::string& target) const;

  struct Event {
    enum class Kind { kOpen, kText, kBinary, kClose } kind;
    web::ConnectionId id;
    std::string text;  // text frame, or the open's target, or the close's reason
    std::vector<std::uint8_t> data;
    std::string remote;
    Close how = Close::kNormal;
  };
  void push(Event e);

  struct Offered {
    const TopicInfo* info;
    web::Channel channel;
    Reader<RawSample> reader;
    std::function<std::vector<RawSample>()> typed;  // a type this participant uses typed (health)
    std::vector<std::pair<web::ConnectionId, std::uint32_t>> subscribers;  // (client, subscription)
    // Latched topics (transient local in DDS): the newest sample of each writer (by
    // header.source_id, at most kLastWriters), sent to a new subscriber at once, as DDS gives it
    // to a late reader: the source selection, the calibration in force, the plan.
    std::map<std::string, std::pair<std::uint64_t, std::shared_ptr<const std::vector<std::uint8_t>>>> last;
  };
  static constexpr std::size_t kLastWriters = 64;
  struct ClientChannel {
    const TopicInfo* topic;
    const introspect::Type* type;
  };
  struct Client {
    bool may_publish = false;
    std::string remote;
    std::map<std::uint32_t, std::uint32_t> subscriptions;  // subscription id -> channel id
    std::map<std::uint32_t, ClientChannel> channels;       // client channel id -> topic
  };
  struct Out {
    eprosima::fastdds::dds::DataWriter* dds = nullptr;
    std::shared_ptr<WriterSeq> seq;
  };

  void handle(Context& ctx, Event& e);
  void handle_text(Context& ctx, web::ConnectionId id, Client& client, const std::string& text);
  void handle_binary(Context& ctx, web::ConnectionId id, Client& client, const std::vector<std::uint8_t>& data);
  void refuse(Context& ctx, web::ConnectionId id, const std::string& field, const std::string& message);
  void unsubscribe(web::ConnectionId id, std::uint32_t subscription, std::uint32_t channel);
  void forward(Context& ctx);
  std::uint64_t stamp_of(Context& ctx, const RawSample& s) const;

  std::string name_;
  web::ServerOptions server_options_;
  std::string token_;
  std::optional<Pattern> publish_;  // set by configure()
  std::vector<const TopicInfo*> topics_;
  std::vector<std::string> fleet_;  // the scenario's vehicles (none: one vehicle)
  // Answers of /api/ (made in configure(), read on the I/O thread).
  std::string scenario_json_;  // without the per-client "publish" key's value
  std::string world_bytes_;
  std::size_t max_pending_ = 20000;

  std::unique_ptr<web::Server> server_;
  Wakeup* wakeup_ = nullptr;
  std::mutex mutex_;
  std::deque<Event> pending_;
  std::uint64_t flooded_ = 0;  // events dropped because the queue was full (guarded by mutex_)

  std::vector<Offered> offered_;  // channel id = index + 1
  std::map<web::ConnectionId, Client> clients_;
  std::map<std::string, Out> writers_;  // by topic, made at the first publish
  std::int64_t last_time_ns_ = 0;
};

}  // namespace devre
