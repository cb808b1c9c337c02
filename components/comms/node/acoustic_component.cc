#include "acoustic_component.h"

#include <algorithm>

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
  for (const auto& [name, m] : modems) {
    m.allow_keys({"follows", "position_m"});
    if (m.has("follows") == m.has("position_m")) m.fail("", "give either follows: sim/state or position_m: [x, y, z]");
    comms_core::Position at;
    if (m.has("position_m")) {
      const auto p = m.numbers("position_m", 3);
      at = {p[0], p[1], p[2]};
    }
    const int id = channel_->add_modem(name, at);
    ids_[name] = id;
    if (m.has("follows")) {
      m.choice("follows", {topics::kSimState.info.name});
      on_vehicle_.push_back(id);
    }
  }
}

void AcousticComponent::activate(Context& ctx) {
  tx_in_ = ctx.bus().reader(topics::kAcousticTx, 256);
  state_in_ = ctx.bus().reader(topics::kSimState, 16);
  rx_out_ = ctx.bus().writer(topics::kAcousticRx, ctx.identity());
}

void AcousticComponent::step(Context& ctx) {
  const std::int64_t now = ctx.now_ns();
  state_in_.take();
  if (const auto& state = state_in_.latest()) {
    const auto& r = state->position_E_m();
    for (const int id : on_vehicle_) channel_->move(id, {r.x(), r.y(), r.z()});
  }
  // Into the water in the order they were handed over, none before what is there already.
  auto packets = tx_in_.take();
  std::stable_sort(packets.begin(), packets.end(),
                   [](const auto& a, const auto& b) { return a.header().stamp_ns() < b.header().stamp_ns(); });
  const std::string topic(topics::kAcousticTx.info.name);
  for (auto& p : packets) {
    const auto from = ids_.find(p.from_modem());
    if (from == ids_.end()) {
      ctx.reject(topic, "from_modem", "no modem '" + p.from_modem() + "' in this scenario");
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
    rx_out_.write_stamped(r, d.received_ns);
  }
}

}  // namespace devre
