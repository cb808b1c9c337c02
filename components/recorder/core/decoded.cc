#include "recorder/decoded.h"

#include <stdexcept>
#include <string_view>

namespace devre::mcap {

const introspect::Type& Decoders::type(std::uint16_t channel) {
  auto hit = types_.find(channel);
  if (hit != types_.end()) return *hit->second;
  const Channel& c = channels_.at(channel);
  auto s = schemas_.find(c.schema_id);
  if (s == schemas_.end()) throw std::runtime_error(path_ + ": channel " + c.topic + " has no schema");
  if (s->second.encoding != "omgidl") {
    throw std::runtime_error(path_ + ": channel " + c.topic + ": schema encoding '" + s->second.encoding +
                             "' (only omgidl is decoded)");
  }
  if (c.message_encoding != "cdr") {
    throw std::runtime_error(path_ + ": channel " + c.topic + ": message encoding '" + c.message_encoding +
                             "' (only cdr is decoded)");
  }
  auto& lib = libraries_[c.schema_id];
  if (!lib) {
    lib = std::make_unique<introspect::TypeLibrary>();
    try {
      lib->parse(std::string_view(reinterpret_cast<const char*>(s->second.data.data()), s->second.data.size()),
                 "schema " + s->second.name);
    } catch (const introspect::IdlError& e) {
      lib.reset();
      throw std::runtime_error(path_ + ": " + e.what());
    }
  }
  const introspect::Type* t = lib->find(s->second.name);
  if (t == nullptr || t->kind != introspect::Kind::kStruct) {
    throw std::runtime_error(path_ + ": schema " + s->second.name + " does not define a struct of that name");
  }
  types_[channel] = t;
  return *t;
}

nlohmann::ordered_json Decoders::decode(const Message& m) {
  const introspect::Type& t = type(m.channel_id);
  try {
    return introspect::decode(t, m.data, m.size);
  } catch (const introspect::DecodeError& e) {
    throw std::runtime_error(path_ + ": " + channel_of(m.channel_id).topic + " message at log time " +
                             std::to_string(m.log_time_ns) + ": " + e.what());
  }
}

Reader::Callbacks callbacks(Decoders& d, std::function<void(const Message&)> on_message) {
  Reader::Callbacks cb;
  cb.on_schema = [&d](const Schema& s) { d.schema(s); };
  cb.on_channel = [&d](const Channel& c) { d.channel(c); };
  cb.on_message = [&d, f = std::move(on_message)](const Message& m) {
    d.see(m);
    f(m);
  };
  return cb;
}

void flatten(const nlohmann::ordered_json& v, const std::string& prefix,
             std::vector<std::pair<std::string, nlohmann::ordered_json>>& out) {
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i) flatten(v[i], prefix + "[" + std::to_string(i) + "]", out);
  } else {
    out.emplace_back(prefix, v);
  }
}

}  // namespace devre::mcap
