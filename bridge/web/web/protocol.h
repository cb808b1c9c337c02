#pragma once
// The Foxglove WebSocket protocol, version 1 (subprotocol `foxglove.websocket.v1`), as the DEVRE
// bridge speaks it: the JSON operations and binary frames of both directions, and the checks a
// client's input must pass. No networking and no DDS here (the server is server.h, the bus side
// bridge/web/node/).
//
// Server -> client, JSON text: serverInfo, status, advertise, unadvertise.
// Server -> client, binary:    0x01 message data  | u32 subscription id | u64 timestamp ns | payload
//                              0x02 time          | u64 timestamp ns
// Client -> server, JSON text: subscribe, unsubscribe, advertise, unadvertise.
// Client -> server, binary:    0x01 message data  | u32 client channel id | payload
// Integers are little endian. Anything else a client sends is a ProtocolError with a message
// that says what was wrong; the bridge answers it with a status message and counts it.

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace devre::web {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";

enum class StatusLevel { kInfo = 0, kWarning = 1, kError = 2 };

// What a client sent that the protocol does not allow.
class ProtocolError : public std::runtime_error {
 public:
  // `field` names the operation or field at fault ("op", "subscriptions[2].channelId").
  ProtocolError(std::string field, const std::string& why)
      : std::runtime_error(field + ": " + why), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

// A channel the server offers (one per DDS topic).
struct Channel {
  std::uint32_t id = 0;
  std::string topic;            // the DDS topic name
  std::string encoding;         // "cdr"
  std::string schema_name;      // "devre::nav::NavState"
  std::string schema;           // the type's self-contained IDL text
  std::string schema_encoding;  // "omgidl"
};

// A channel a client advertises to publish on.
struct ClientChannel {
  std::uint32_t id = 0;
  std::string topic;
  std::string encoding;
  std::string schema_name;
};

struct Subscribe {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> subscriptions;  // (subscription id, channel id)
};
struct Unsubscribe {
  std::vector<std::uint32_t> subscription_ids;
};
struct ClientAdvertise {
  std::vector<ClientChannel> channels;
};
struct ClientUnadvertise {
  std::vector<std::uint32_t> channel_ids;
};
using ClientOp = std::variant<Subscribe, Unsubscribe, ClientAdvertise, ClientUnadvertise>;

// Parses a client's text frame. Throws ProtocolError: not JSON, not an object, no or an unknown
// `op` (operations of the protocol this bridge does not offer are named as such), a missing
// field or one of the wrong type, an id outside 0..2^32-1.
ClientOp parse_client_text(const std::string& text);

// A client's binary frame: message data on one of its channels.
struct ClientData {
  std::uint32_t channel_id = 0;
  const std::uint8_t* payload = nullptr;
  std::size_t size = 0;
};
// Throws ProtocolError: empty, an unknown opcode, shorter than its header.
ClientData parse_client_binary(const std::uint8_t* data, std::size_t size);

std::string server_info_json(const std::string& name, const std::vector<std::string>& capabilities,
                             const std::string& session_id, const std::map<std::string, std::string>& metadata);
std::string status_json(StatusLevel level, const std::string& message);
std::string advertise_json(const std::vector<Channel>& channels);
std::string unadvertise_json(const std::vector<std::uint32_t>& channel_ids);

// The binary server frames.
std::vector<std::uint8_t> message_frame(std::uint32_t subscription_id, std::uint64_t timestamp_ns,
                                        const std::uint8_t* payload, std::size_t size);
std::vector<std::uint8_t> time_frame(std::uint64_t timestamp_ns);

}  // namespace devre::web
