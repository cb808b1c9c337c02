#include "console_component.h"

#include "devre/builtin.h"
#include "devre/runtime/dds.h"
#include "devre/runtime/log.h"
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>

#include "devre/behaviors.h"
#include "devre/runtime/install.h"
#include "devre/runtime/scenario.h"
#include "world/world_file.h"

namespace devre {
namespace {

using nlohmann::json;

// The operator's topics: what the paper's HMI commands.
std::string default_publish() {
  std::string re;
  for (const auto& t : topics::operator_topics()) re += (re.empty() ? "" : "|") + t;
  return re;
}

json yaml_to_json(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      json j = json::object();
      for (const auto& kv : node) j[kv.first.as<std::string>()] = yaml_to_json(kv.second);
      return j;
    }
    case YAML::NodeType::Sequence: {
      json j = json::array();
      for (const auto& v : node) j.push_back(yaml_to_json(v));
      return j;
    }
    case YAML::NodeType::Scalar: {
      const std::string s = node.Scalar();
      if (s == "true") return true;
      if (s == "false") return false;
      char* end = nullptr;
      const double d = std::strtod(s.c_str(), &end);
      if (!s.empty() && end == s.c_str() + s.size() && std::isfinite(d)) return d;
      return s;
    }
    default:
      return nullptr;
  }
}

std::string random_token() {
  std::random_device rd;
  std::uniform_int_distribution<int> hex(0, 15);
  std::string t;
  for (int i = 0; i < 32; ++i) t += "0123456789abcdef"[hex(rd)];
  return t;
}

bool same_token(const std::string& a, const std::string& b) {
  // Constant time in the length of the secret.
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

// The world as the console draws it: depths on a grid of at most 256 cells a side (block means).
json world_summary(const world::World& w, const std::string& name, std::string& bytes) {
  const world::HeightMap& m = w.map;
  const int stride = std::max(1, static_cast<int>(std::ceil(std::max(m.rows(), m.cols()) / 256.0)));
  const int rows = m.rows() / stride, cols = m.cols() / stride;
  std::vector<float> grid(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      double sum = 0;
      for (int i = 0; i < stride; ++i) {
        for (int k = 0; k < stride; ++k) sum += static_cast<double>(m.depth_cell_m(r * stride + i, c * stride + k));
      }
      grid[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c)] =
          static_cast<float>(sum / (stride * stride));
    }
  }
  bytes.resize(grid.size() * sizeof(float));
  for (std::size_t i = 0; i < grid.size(); ++i) {
    std::uint32_t u;
    std::memcpy(&u, &grid[i], 4);
    for (int b = 0; b < 4; ++b) bytes[i * 4 + static_cast<std::size_t>(b)] = static_cast<char>(u >> (8 * b));
  }
  const double res = m.resolution_m() * stride;
  return {{"name", name},
          {"rows", rows},
          {"cols", cols},
          {"resolution_m", res},
          {"x_max_m", m.x_max_m()},
          {"x_min_m", m.x_max_m() - rows * res},
          {"y_min_m", m.y_min_m()},
          {"y_max_m", m.y_min_m() + cols * res},
          {"start_m", {w.start_E_m.x(), w.start_E_m.y()}},
          {"min_depth_m", m.min_depth_m()},
          {"max_depth_m", m.max_depth_m()}};
}

}  // namespace

void ConsoleComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  s.allow_keys({"port", "listen", "token", "topics", "publish", "www", "max_frame_kb", "rate_hz", "tls_cert", "tls_key"});
  name_ = config.name;
  rate_hz_ = s.number_or("rate_hz", 100.0, Range::between(1.0, 1000.0));
  server_options_.port = static_cast<std::uint16_t>(s.integer_or("port", 8765, Range::between(0, 65535)));
  server_options_.address = s.string_or("listen", "127.0.0.1");
  server_options_.www = s.string_or("www", (install::data_dir() / "console").string());
  // https and wss (docs/CONSOLE.md, "TLS"): both files or neither.
  if (s.has("tls_cert") || s.has("tls_key")) {
    server_options_.tls_cert = s.file_path("tls_cert");
    server_options_.tls_key = s.file_path("tls_key");
  }
  server_options_.max_frame_bytes =
      static_cast<std::size_t>(s.integer_or("max_frame_kb", 1024, Range::between(1, 64 * 1024))) << 10;
  const char* env = std::getenv("DEVRE_CONSOLE_TOKEN");
  token_ = s.string_or("token", env != nullptr ? env : "");
  try {
    publish_.emplace(s.string_or("publish", default_publish()));
  } catch (const PatternError& e) {
    s.fail("publish", e.what());
  }
  // A fleet's: every vehicle's topics too (topics::of_fleet); `publish` and `topics` match the
  // declared names (hmi/teleop is every vehicle's).
  fleet_ = config.scenario != nullptr ? config.scenario->vehicle_names() : std::vector<std::string>{};
  if (const Ports* ports = this->ports()) {
    for (const auto& t : topics::all()) {
      const std::string name(t.name);
      if (publish_->matches(name) && !ports->allows_write(name)) {
        s.fail("publish", "'" + publish_->expression() + "' lets clients publish " + name +
                              ", which is not one of the operator's topics (" + default_publish() + ")");
      }
    }
  }
  const std::string topics = s.string_or("topics", ".*");
  try {
    const Pattern re(topics);
    topics_.clear();
    for (const TopicInfo* t : topics::of_fleet(fleet_)) {
      if (re.matches(topics::declared_name(t->name))) topics_.push_back(t);
    }
  } catch (const PatternError& e) {
    s.fail("topics", e.what());
  }
  if (topics_.empty()) s.fail("topics", "matches no topic");
  if (!web::is_loopback(server_options_.address) && token_.empty()) token_ = random_token();

  // What the page asks of the run: made once here, answered from the I/O thread.
  json scenario = {{"name", ""}, {"description", ""}, {"mode", ""}, {"lockstep", false}, {"instances", json::array()},
                   {"reactive", nullptr}, {"world", nullptr}, {"vehicles", json::array()}, {"shared_topics", json::array()}};
  world_bytes_.clear();
  // The mission-to-behaviour contract (devre/behaviors.h), for the page's behaviour forms: each
  // kind's parameters with their defaults (null: none), those every kind takes, each key's unit.
  json contract = {{"kinds", json::object()}, {"common", json::object()}, {"params", json::object()}};
  for (const auto& [kind, spec] : behaviors::kinds()) {
    json params = json::object();
    for (const auto& [key, def] : spec.params) params[key] = def && std::isfinite(*def) ? json(*def) : json(nullptr);
    contract["kinds"][kind] = params;
  }
  for (const auto& [key, def] : behaviors::common_params()) contract["common"][key] = def;
  for (const auto& [key, p] : behaviors::params()) contract["params"][key] = {{"unit", p.unit}, {"meaning", p.meaning}};
  scenario["behaviors"] = contract;
  for (const auto& t : topics::all()) {  // what a fleet's vehicles share; every other is each one's own
    if (t.shared) scenario["shared_topics"].push_back(std::string(t.name));
  }
  if (const Scenario* sc = config.scenario) {
    scenario["name"] = sc->name();
    scenario["description"] = sc->description();
    scenario["mode"] = sc->mode();
    scenario["lockstep"] = sc->clock_mode() == "lockstep";
    scenario["vehicles"] = fleet_;  // a fleet's; [] for one vehicle
    for (const auto& inst : sc->instances()) {
      json i = {{"name", inst.name}, {"kind", inst.kind}, {"role", to_string(inst.role)}, {"vehicle", inst.vehicle}};
      if (inst.role == Role::kSensor || inst.role == Role::kActuator) i["source"] = to_string(inst.source);
      scenario["instances"].push_back(i);
      if (inst.kind == "reactive") scenario["reactive"] = yaml_to_json(inst.section.yaml());
    }
    if (sc->world()) {
      const world::World w = world::load_world(*sc->world());
      scenario["world"] = world_summary(w, sc->world()->string_or("name", ""), world_bytes_);
    }
  }
  scenario_json_ = scenario.dump();
}

bool ConsoleComponent::may_publish(const std::string& target) const {
  if (token_.empty()) return true;  // loopback without a token: this machine's users
  const auto given = web::query_value(target, "token");
  return given && same_token(*given, token_);
}

void ConsoleComponent::activate(Context& ctx) {
  wakeup_ = &ctx.wakeup();
  offered_.clear();
  offered_.reserve(topics_.size());
  for (const TopicInfo* t : topics_) {
    const introspect::Type* type = introspect::TypeLibrary::embedded().find(t->type_name);
    if (type == nullptr) throw std::logic_error("type " + std::string(t->type_name) + " missing from the IDL");
    Offered o{t, {}, {}, {}, {}, {}};
    o.channel.id = static_cast<std::uint32_t>(offered_.size() + 1);
    o.channel.topic = std::string(t->name);
    o.channel.encoding = "cdr";
    o.channel.schema_name = std::string(t->type_name);
    o.channel.schema = introspect::to_idl(*type);
    o.channel.schema_encoding = "omgidl";
    if (t->name == topics::kHealth.info.name && ctx.bus().typed(t->type_name)) {
      // The host's heartbeats use this participant's typed Health: read it typed, send it serialized.
      o.typed = typed_as_raw(ctx.bus(), topics::kHealth, 1024, &ctx.wakeup());
    } else {
      o.reader = ctx.bus().raw_reader(*t, 4096, &ctx.wakeup());
    }
    offered_.push_back(std::move(o));
  }
  // Writers for what clients may publish, now: created at the first command, a volatile reader
  // would miss it while discovery runs.
  writers_.clear();
  for (const TopicInfo* t : topics::of_fleet(fleet_)) {
    if (!publish_->matches(topics::declared_name(t->name)) || ctx.bus().typed(t->type_name)) continue;
    Out out;
    out.dds = ctx.bus().raw_writer(*t);
    out.seq = ctx.bus().track_writer(*t, name_, true, out.dds);
    writers_.emplace(std::string(t->name), std::move(out));
  }
  web::ServerHandler& handler = *this;
  server_ = std::make_unique<web::Server>(server_options_, handler);
  const std::string host = server_options_.address == "0.0.0.0" ? "HOST" : server_options_.address;
  spdlog::info("{}: console at {}://{}:{}/{}", name_, server_options_.tls() ? "https" : "http", host, server_->port(),
               web::is_loopback(server_options_.address) && token_.empty() ? "" : "?token=" + token_);
}

void ConsoleComponent::push(Event e) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (pending_.size() >= max_pending_ && e.kind != Event::Kind::kOpen && e.kind != Event::Kind::kClose) {
      ++flooded_;
      return;
    }
    pending_.push_back(std::move(e));
  }
  if (wakeup_ != nullptr) wakeup_->notify();
}

void ConsoleComponent::on_open(web::ConnectionId id, const std::string& target, const std::string& remote) {
  push(Event{Event::Kind::kOpen, id, target, {}, remote});
}
void ConsoleComponent::on_text(web::ConnectionId id, std::string text) {
  push(Event{Event::Kind::kText, id, std::move(text), {}, {}});
}
void ConsoleComponent::on_binary(web::ConnectionId id, std::vector<std::uint8_t> data) {
  push(Event{Event::Kind::kBinary, id, {}, std::move(data), {}});
}
void ConsoleComponent::on_close(web::ConnectionId id, Close how, const std::string& why) {
  push(Event{Event::Kind::kClose, id, why, {}, {}, how});
}

std::optional<web::HttpResponse> ConsoleComponent::on_api(const std::string& target) {
  const std::string path = target.substr(0, target.find('?'));
  if (path == "/api/scenario") {
    json j = json::parse(scenario_json_);
    j["publish"] = may_publish(target);
    j["token_required"] = !token_.empty();
    return web::HttpResponse{200, "application/json", j.dump()};
  }
  if (path == "/api/world") {
    if (world_bytes_.empty()) return web::HttpResponse{404, "text/plain", "this run has no world\n"};
    return web::HttpResponse{200, "application/octet-stream", world_bytes_};
  }
  return std::nullopt;
}

void ConsoleComponent::refuse(Context& ctx, web::ConnectionId id, const std::string& field, const std::string& message) {
  // Health counts by a fixed reason per field (a client's own words would make its list grow
  // without bound); the client gets the whole message.
  static const std::map<std::string, std::string> kWhy = {
      {"message", "not JSON or not an object"},
      {"op", "an unknown operation or a missing or wrong field"},
      {"subscribe", "no such channel"},
      {"advertise", "not a topic, encoding or schema clients may publish"},
      {"publish", "no or a wrong token"},
      {"binary", "not a message data frame"},
      {"channel", "data on a channel the client never advertised"},
      {"payload", "a payload that is not the topic's type"},
  };
  auto it = kWhy.find(field);
  ctx.reject(kClientInput, field, it != kWhy.end() ? it->second : "bad input");
  if (server_) server_->send_text(id, web::status_json(web::StatusLevel::kError, message));
}

void ConsoleComponent::unsubscribe(web::ConnectionId id, std::uint32_t subscription, std::uint32_t channel) {
  if (channel == 0 || channel > offered_.size()) return;
  auto& subs = offered_[channel - 1].subscribers;
  subs.erase(std::remove(subs.begin(), subs.end(), std::make_pair(id, subscription)), subs.end());
}

void ConsoleComponent::handle_text(Context& ctx, web::ConnectionId id, Client& client, const std::string& text) {
  web::ClientOp op;
  try {
    op = web::parse_client_text(text);
  } catch (const web::ProtocolError& e) {
    refuse(ctx, id, e.field() == "message" ? "message" : "op", e.what());
    return;
  }
  if (auto* s = std::get_if<web::Subscribe>(&op)) {
    for (const auto& [sub, channel] : s->subscriptions) {
      if (channel == 0 || channel > offered_.size()) {
        refuse(ctx, id, "subscribe", "subscribe: no channel " + std::to_string(channel));
        continue;
      }
      if (auto it = client.subscriptions.find(sub); it != client.subscriptions.end()) unsubscribe(id, sub, it->second);
      client.subscriptions[sub] = channel;
      Offered& o = offered_[channel - 1];
      o.subscribers.emplace_back(id, sub);
      for (const auto& [writer, sample] : o.last) {
        server_->send_binary(id, std::make_shared<const std::vector<std::uint8_t>>(
                                     web::message_frame(sub, sample.first, sample.second->data(), sample.second->size())));
      }
    }
  } else if (auto* u = std::get_if<web::Unsubscribe>(&op)) {
    for (std::uint32_t sub : u->subscription_ids) {
      auto it = client.subscriptions.find(sub);
      if (it == client.subscriptions.end()) continue;  // the protocol allows stale ids
      unsubscribe(id, sub, it->second);
      client.subscriptions.erase(it);
    }
  } else if (auto* a = std::get_if<web::ClientAdvertise>(&op)) {
    if (!client.may_publish) {
      refuse(ctx, id, "publish", "advertise: this connection may not publish (no or a wrong token)");
      return;
    }
    for (const auto& c : a->channels) {
      const TopicInfo* topic = topics::find_named(c.topic);
      if (topic == nullptr || writers_.find(c.topic) == writers_.end()) {
        refuse(ctx, id, "advertise", "advertise: '" + c.topic + "' is not a topic clients may publish (" + publish_->expression() + ")");
        continue;
      }
      if (c.encoding != "cdr") {
        refuse(ctx, id, "advertise", "advertise: " + c.topic + ": encoding '" + c.encoding + "', this bridge takes cdr");
        continue;
      }
      if (!c.schema_name.empty() && c.schema_name != topic->type_name) {
        refuse(ctx, id, "advertise", "advertise: " + c.topic + " carries " + std::string(topic->type_name) + ", not '" + c.schema_name + "'");
        continue;
      }
      client.channels[c.id] = ClientChannel{topic, introspect::TypeLibrary::embedded().find(topic->type_name)};
    }
  } else if (auto* ua = std::get_if<web::ClientUnadvertise>(&op)) {
    for (std::uint32_t c : ua->channel_ids) client.channels.erase(c);
  }
}

void ConsoleComponent::handle_binary(Context& ctx, web::ConnectionId id, Client& client, const std::vector<std::uint8_t>& data) {
  web::ClientData d;
  try {
    d = web::parse_client_binary(data.data(), data.size());
  } catch (const web::ProtocolError& e) {
    refuse(ctx, id, "binary", e.what());
    return;
  }
  if (!client.may_publish) {
    refuse(ctx, id, "publish", "message data: this connection may not publish (no or a wrong token)");
    return;
  }
  auto it = client.channels.find(d.channel_id);
  if (it == client.channels.end()) {
    refuse(ctx, id, "channel", "message data on channel " + std::to_string(d.channel_id) + ", which this client never advertised");
    return;
  }
  const ClientChannel& ch = it->second;
  Out& out = writers_.at(std::string(ch.topic->name));
  RawSample raw;
  try {
    auto sample = introspect::decode(*ch.type, d.payload, d.size);
    auto& h = sample["header"];
    h["stamp_ns"] = ctx.now_ns();
    h["seq"] = out.seq->seq.load() + 1;
    h["source"] = "SOURCE_REAL";
    h["source_id"] = name_;
    raw.bytes = introspect::encode(*ch.type, sample);
  } catch (const std::exception& e) {
    refuse(ctx, id, "payload", std::string(ch.topic->name) + ": the payload is not a " + std::string(ch.topic->type_name) + " (" + e.what() + ")");
    return;
  }
  raw.header_.parse(raw.bytes);
  if (out.dds->write(&raw)) {
    out.seq->seq.store(raw.header().seq(), std::memory_order_release);
    ctx.bus().counters().samples_out.fetch_add(1, std::memory_order_relaxed);
  } else {
    ctx.error("writing " + std::string(ch.topic->name) + " for a client failed");
  }
}

void ConsoleComponent::handle(Context& ctx, Event& e) {
  switch (e.kind) {
    case Event::Kind::kOpen: {
      Client c;
      c.may_publish = may_publish(e.text);
      c.remote = e.remote;
      clients_[e.id] = c;
      std::vector<std::string> caps = {"time"};
      if (c.may_publish) caps.insert(caps.begin(), "clientPublish");
      server_->send_text(e.id, web::server_info_json("devre " + name_, caps, std::to_string(e.id),
                                                     {{"publish_topics", publish_->expression()}}));
      if (!c.may_publish && !token_.empty()) {
        server_->send_text(e.id, web::status_json(web::StatusLevel::kWarning,
                                                  "watching only: publishing needs the console's token (?token=...)"));
      }
      std::vector<web::Channel> channels;
      for (const auto& o : offered_) channels.push_back(o.channel);
      server_->send_text(e.id, web::advertise_json(channels));
      spdlog::info("{}: client {} from {} ({})", name_, e.id, e.remote, c.may_publish ? "may publish" : "watching");
      break;
    }
    case Event::Kind::kClose: {
      auto it = clients_.find(e.id);
      if (it == clients_.end()) break;
      for (const auto& [sub, channel] : it->second.subscriptions) unsubscribe(e.id, sub, channel);
      clients_.erase(it);
      if (e.how == Close::kTooBig) ctx.reject(kClientInput, "frame", "larger than max_frame_kb; connection closed");
      break;
    }
    case Event::Kind::kText:
    case Event::Kind::kBinary: {
      auto it = clients_.find(e.id);
      if (it == clients_.end()) break;
      if (e.kind == Event::Kind::kText) handle_text(ctx, e.id, it->second, e.text);
      else handle_binary(ctx, e.id, it->second, e.data);
      break;
    }
  }
}

// When a sample arrived, on the scenario clock (as the recorder logs it).
std::uint64_t ConsoleComponent::stamp_of(Context& ctx, const RawSample& s) const {
  std::int64_t t = s.received_tick_ns >= 0 ? s.received_tick_ns : s.header().stamp_ns();
  if (!ctx.lockstep()) {
    const auto age = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - s.received).count();
    t = ctx.now_ns() - std::max<std::int64_t>(0, age);
  }
  return static_cast<std::uint64_t>(std::max<std::int64_t>(0, t));
}

void ConsoleComponent::forward(Context& ctx) {
  const std::int64_t now_ns = ctx.now_ns();
  for (auto& o : offered_) {
    auto samples = o.typed ? o.typed() : o.reader.take();
    for (auto& s : samples) {
      const std::uint64_t t = stamp_of(ctx, s);
      auto payload = std::make_shared<const std::vector<std::uint8_t>>(std::move(s.bytes));
      for (const auto& [client, sub] : o.subscribers) {
        server_->send_binary(client, std::make_shared<const std::vector<std::uint8_t>>(
                                         web::message_frame(sub, t, payload->data(), payload->size())));
      }
      if (o.info->profile != qos::kLatched) continue;
      auto it = o.last.find(s.header().source_id());
      if (it != o.last.end()) it->second = {t, std::move(payload)};
      else if (o.last.size() < kLastWriters) o.last.emplace(s.header().source_id(), std::make_pair(t, std::move(payload)));
    }
  }
  if (!clients_.empty() && now_ns - last_time_ns_ >= 100'000'000) {
    last_time_ns_ = now_ns;
    auto frame = std::make_shared<const std::vector<std::uint8_t>>(web::time_frame(static_cast<std::uint64_t>(std::max<std::int64_t>(0, now_ns))));
    for (const auto& [id, c] : clients_) server_->send_binary(id, frame);
  }
}

void ConsoleComponent::step(Context& ctx) {
  std::deque<Event> events;
  std::uint64_t flooded = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    events.swap(pending_);
    std::swap(flooded, flooded_);
  }
  if (flooded > 0) {
    for (std::uint64_t i = 0; i < flooded; ++i) ctx.reject(kClientInput, "flood", "more client messages than the bridge queues");
  }
  for (auto& e : events) handle(ctx, e);
  forward(ctx);
}

void ConsoleComponent::deactivate(Context&) { server_.reset(); }

void ConsoleComponent::shutdown() {
  server_.reset();
  clients_.clear();
  offered_.clear();
  writers_.clear();
  wakeup_ = nullptr;
}

// The kind's factory (devre/builtin.h).
std::unique_ptr<Component> builtin::console() { return std::make_unique<ConsoleComponent>(); }

}  // namespace devre
