#include "acoustic_component.h"

#include <algorithm>

#include "devre/builtin.h"
#include "devre/runtime/scenario.h"

namespace devre {

void AcousticComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  s.allow_keys({"rate_hz", "modems", "modem"});
  rate_hz_ = s.number_or("rate_hz", 100.0, {0.0, 1000.0, true});
  const comms_core::ModemParams params = s.has("modem") ? comms_core::read_modem(s.child("modem")) : comms_core::ModemParams{};
  channel_.emplace(params, config.scenario != nullptr ? config.scenario->seed_for(config.name) : 1);
  const auto modems = s.child("modems").entries();
  if (modems.size() < 2) s.fail("modems", "needs two modems at least (a vehicle's and the surface station's)");
  groups_.clear();
  groups_[""];  // the topics as declared: the surface station's, a one-vehicle scenario's modem
  for (const auto& [name, m] : modems) {
    m.allow_keys({"follows", "position_m", "vehicle"});
    if (m.has("follows") + m.has("position_m") + m.has("vehicle") != 1) {
      m.fail("", "give one of follows: sim/state, vehicle: NAME (a fleet's) or position_m: [x, y, z]");
    }
    comms_core::Position at;
    if (m.has("position_m")) {
      const auto p = m.numbers("position_m", 3);
      at = {p[0], p[1], p[2]};
    }
    const int id = channel_->add_modem(name, at);
    ids_[name] = id;
    if (m.has("follows")) {
      m.choice("follows", {topics::kSimState.info.name});
      groups_[""].on_vehicle.push_back(id);
    }
    std::string vehicle;
    if (m.has("vehicle")) {
      std::vector<std::string> fleet = config.scenario != nullptr ? config.scenario->vehicle_names() : std::vector<std::string>{};
      if (fleet.empty()) m.fail("vehicle", "the scenario has no vehicles: (use follows: sim/state)");
      vehicle = m.string("vehicle");
      if (std::find(fleet.begin(), fleet.end(), vehicle) == fleet.end()) {
        m.fail("vehicle", "no vehicle '" + vehicle + "' in the scenario (allowed: " + join(fleet) + ")");
      }
      groups_[vehicle].on_vehicle.push_back(id);
    }
    groups_[vehicle].modems.insert(id);
  }
}

void AcousticComponent::activate(Context& ctx) {
  for (auto& [vehicle, g] : groups_) {
    g.tx_in = ctx.bus().reader(topics::of_vehicle(topics::kAcousticTx, vehicle), 256);
    g.rx_out = ctx.bus().writer(topics::of_vehicle(topics::kAcousticRx, vehicle), ctx.identity());
    if (!g.on_vehicle.empty()) g.state_in = ctx.bus().reader(topics::of_vehicle(topics::kSimState, vehicle), 16);
  }
}

void AcousticComponent::step(Context& ctx) {
  const std::int64_t now = ctx.now_ns();
  struct Handed {
    comms::AcousticPacket packet;
    const Group* group;
    std::string topic;
  };
  std::vector<Handed> packets;
  for (auto& [vehicle, g] : groups_) {
    if (!g.on_vehicle.empty()) {
      g.state_in.take();
      if (const auto& state = g.state_in.latest()) {
        const auto& r = state->position_E_m();
        for (const int id : g.on_vehicle) channel_->move(id, {r.x(), r.y(), r.z()});
      }
    }
    const std::string topic(topics::of_vehicle(topics::kAcousticTx.info, vehicle).name);
    for (auto& p : g.tx_in.take()) packets.push_back({std::move(p), &g, topic});
  }
  // Into the water in the order they were handed over, none before what is there already.
  std::stable_sort(packets.begin(), packets.end(), [](const Handed& a, const Handed& b) {
    return a.packet.header().stamp_ns() < b.packet.header().stamp_ns();
  });
  for (auto& [p, group, topic] : packets) {
    const auto from = ids_.find(p.from_modem());
    if (from == ids_.end()) {
      ctx.reject(topic, "from_modem", "no modem '" + p.from_modem() + "' in this scenario");
      continue;
    }
    if (group->modems.count(from->second) == 0) {
      ctx.reject(topic, "from_modem", "modem '" + p.from_modem() + "' does not send on " + topic);
      continue;
    }
    int to = comms_core::kBroadcast;
    if (!p.to_modem().empty()) {
      const auto it = ids_.find(p.to_modem());
      if (it == ids_.end()) {
        ctx.reject(topic, "to_modem", "no modem '" + p.to_modem() + "' in this scenario");
        continue;
      }
      to = it->second;
    }
    const std::int64_t at = std::max(p.header().stamp_ns(), last_send_ns_);
    const auto sent = channel_->send(from->second, to, std::move(p.payload()), at);
    if (sent == comms_core::AcousticChannel::Sent::kBusy) {
      ctx.reject(topic, "from_modem", "modem '" + p.from_modem() + "' is still sending its last packet (half duplex)");
    } else if (sent == comms_core::AcousticChannel::Sent::kTooLong) {
      ctx.reject(topic, "payload", "longer than the modem's " + std::to_string(channel_->params().max_packet_bytes) + " bytes");
    } else {
      last_send_ns_ = at;
    }
  }
  for (auto& d : channel_->advance(now)) {
    comms::AcousticReception r;
    r.from_modem(channel_->name(d.from));
    r.to_modem(channel_->name(d.to));
    r.payload(std::move(d.payload));
    r.sent_ns(d.sent_ns);
    r.range_m(d.range_m);
    for (auto& [vehicle, g] : groups_) {  // to the receiving modem's topic
      if (g.modems.count(d.to) != 0) g.rx_out.write_stamped(r, d.received_ns);
    }
  }
}

// The kind's factory (devre/builtin.h).
std::unique_ptr<Component> builtin::acoustic() { return std::make_unique<AcousticComponent>(); }

}  // namespace devre
