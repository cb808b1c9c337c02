#include "web/protocol.h"

#include <nlohmann/json.hpp>

#include <cstring>
#include <limits>

namespace devre::web {
namespace {

using nlohmann::json;

// Operations of the protocol that this bridge does not offer (no capability advertises them).
bool known_unsupported(const std::string& op) {
  static const char* const kOps[] = {"getParameters", "setParameters", "subscribeParameterUpdates",
                                     "unsubscribeParameterUpdates", "subscribeConnectionGraph",
                                     "unsubscribeConnectionGraph", "fetchAsset"};
  for (const char* o : kOps) {
    if (op == o) return true;
  }
  return false;
}

const json& member(const json& object, const char* key, const std::string& where) {
  auto it = object.find(key);
  if (it == object.end()) throw ProtocolError(where + key, "missing");
  return *it;
}

std::uint32_t id_of(const json& object, const char* key, const std::string& where) {
  const json& v = member(object, key, where);
  if (!v.is_number_integer() && !v.is_number_unsigned()) throw ProtocolError(where + key, "not an integer");
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > std::numeric_limits<std::uint32_t>::max()) throw ProtocolError(where + key, "out of range 0..4294967295");
    return static_cast<std::uint32_t>(u);
  }
  const auto i = v.get<std::int64_t>();
  if (i < 0 || i > static_cast<std::int64_t>(std::numeric_limits<std::uint32_t>::max())) {
    throw ProtocolError(where + key, "out of range 0..4294967295");
  }
  return static_cast<std::uint32_t>(i);
}

std::string string_of(const json& object, const char* key, const std::string& where) {
  const json& v = member(object, key, where);
  if (!v.is_string()) throw ProtocolError(where + key, "not a string");
  return v.get<std::string>();
}

const json& array_of(const json& object, const char* key) {
  const json& v = member(object, key, "");
  if (!v.is_array()) throw ProtocolError(key, "not an array");
  return v;
}

std::string at(const char* key, std::size_t i) { return std::string(key) + "[" + std::to_string(i) + "]."; }

std::vector<std::uint32_t> ids_of(const json& object, const char* key) {
  const json& list = array_of(object, key);
  std::vector<std::uint32_t> ids;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const json wrapper = {{"id", list[i]}};
    try {
      ids.push_back(id_of(wrapper, "id", ""));
    } catch (const ProtocolError& e) {
      throw ProtocolError(std::string(key) + "[" + std::to_string(i) + "]", "not an id in 0..4294967295");
    }
  }
  return ids;
}

void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put_u64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

}  // namespace

ClientOp parse_client_text(const std::string& text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw ProtocolError("message", std::string("not JSON (") + e.what() + ")");
  }
  if (!j.is_object()) throw ProtocolError("message", "not a JSON object");
  const std::string op = string_of(j, "op", "");
  if (op == "subscribe") {
    const json& list = array_of(j, "subscriptions");
    Subscribe s;
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (!list[i].is_object()) throw ProtocolError("subscriptions[" + std::to_string(i) + "]", "not an object");
      s.subscriptions.emplace_back(id_of(list[i], "id", at("subscriptions", i)),
                                   id_of(list[i], "channelId", at("subscriptions", i)));
    }
    return s;
  }
  if (op == "unsubscribe") return Unsubscribe{ids_of(j, "subscriptionIds")};
  if (op == "advertise") {
    const json& list = array_of(j, "channels");
    ClientAdvertise a;
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (!list[i].is_object()) throw ProtocolError("channels[" + std::to_string(i) + "]", "not an object");
      const std::string where = at("channels", i);
      ClientChannel c;
      c.id = id_of(list[i], "id", where);
      c.topic = string_of(list[i], "topic", where);
      c.encoding = string_of(list[i], "encoding", where);
      c.schema_name = list[i].contains("schemaName") ? string_of(list[i], "schemaName", where) : std::string();
      a.channels.push_back(std::move(c));
    }
    return a;
  }
  if (op == "unadvertise") return ClientUnadvertise{ids_of(j, "channelIds")};
  if (known_unsupported(op)) throw ProtocolError("op", "'" + op + "' is not offered by this server (not in its capabilities)");
  throw ProtocolError("op", "unknown operation '" + op + "'");
}

ClientData parse_client_binary(const std::uint8_t* data, std::size_t size) {
  if (size == 0) throw ProtocolError("binary", "empty frame");
  if (data[0] == 0x02) throw ProtocolError("binary", "service call requests are not offered by this server");
  if (data[0] != 0x01) throw ProtocolError("binary", "unknown opcode " + std::to_string(data[0]));
  if (size < 5) throw ProtocolError("binary", "message data shorter than its 5-byte header");
  ClientData d;
  d.channel_id = static_cast<std::uint32_t>(data[1]) | static_cast<std::uint32_t>(data[2]) << 8 |
                 static_cast<std::uint32_t>(data[3]) << 16 | static_cast<std::uint32_t>(data[4]) << 24;
  d.payload = data + 5;
  d.size = size - 5;
  return d;
}

std::string server_info_json(const std::string& name, const std::vector<std::string>& capabilities,
                             const std::string& session_id, const std::map<std::string, std::string>& metadata) {
  return json{{"op", "serverInfo"},
              {"name", name},
              {"capabilities", capabilities},
              {"supportedEncodings", {"cdr"}},
              {"metadata", metadata},
              {"sessionId", session_id}}
      .dump();
}

std::string status_json(StatusLevel level, const std::string& message) {
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump(
      -1, ' ', false, json::error_handler_t::replace);
}

std::string advertise_json(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const auto& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  }
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string unadvertise_json(const std::vector<std::uint32_t>& channel_ids) {
  return json{{"op", "unadvertise"}, {"channelIds", channel_ids}}.dump();
}

std::vector<std::uint8_t> message_frame(std::uint32_t subscription_id, std::uint64_t timestamp_ns,
                                        const std::uint8_t* payload, std::size_t size) {
  std::vector<std::uint8_t> f(1 + 4 + 8 + size);
  f[0] = 0x01;
  put_u32(f.data() + 1, subscription_id);
  put_u64(f.data() + 5, timestamp_ns);
  if (size > 0) std::memcpy(f.data() + 13, payload, size);
  return f;
}

std::vector<std::uint8_t> time_frame(std::uint64_t timestamp_ns) {
  std::vector<std::uint8_t> f(9);
  f[0] = 0x02;
  put_u64(f.data() + 1, timestamp_ns);
  return f;
}

}  // namespace devre::web
