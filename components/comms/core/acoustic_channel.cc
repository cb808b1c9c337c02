#include "comms/acoustic_channel.h"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace devre::comms_core {

double ModemParams::loss_at(double range) const {
  if (range > range_m) return 1.0;
  if (range <= near_m) return loss_near;
  const double f = (range - near_m) / (range_m - near_m);
  return loss_near + (loss_far - loss_near) * std::pow(f, loss_exponent);
}

std::int64_t ModemParams::air_time_ns(std::size_t bytes) const {
  return static_cast<std::int64_t>(std::llround(static_cast<double>(bytes) * 8.0 / bit_rate_bps * 1e9));
}

ModemParams read_modem(const ConfigNode& node) {
  node.allow_keys({"sound_speed_mps", "range_m", "bit_rate_bps", "max_packet_bytes", "near_m", "loss_near", "loss_far",
                   "loss_exponent"});
  ModemParams p;
  p.sound_speed_mps = node.number_or("sound_speed_mps", p.sound_speed_mps, Range::between(1400.0, 1600.0));
  p.range_m = node.number_or("range_m", p.range_m, Range::positive());
  p.bit_rate_bps = node.number_or("bit_rate_bps", p.bit_rate_bps, Range::positive());
  // At most what comms::AcousticPacket carries (idl/comms.idl: sequence<octet, 256>).
  p.max_packet_bytes = static_cast<int>(node.integer_or("max_packet_bytes", p.max_packet_bytes, Range::between(1, 256)));
  p.near_m = node.number_or("near_m", p.near_m, Range::at_least(0.0));
  if (p.near_m >= p.range_m) node.fail("near_m", "must be below range_m (" + std::to_string(p.range_m) + " m)");
  p.loss_near = node.number_or("loss_near", p.loss_near, Range::between(0.0, 1.0));
  p.loss_far = node.number_or("loss_far", p.loss_far, Range::between(0.0, 1.0));
  if (p.loss_far < p.loss_near) node.fail("loss_far", "must not be below loss_near: loss grows with range");
  p.loss_exponent = node.number_or("loss_exponent", p.loss_exponent, Range::positive());
  return p;
}

namespace {

double distance_m(const Position& a, const Position& b) {
  const double dx = a.x_m - b.x_m, dy = a.y_m - b.y_m, dz = a.z_m - b.z_m;
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// Half-open intervals [a0, a1) and [b0, b1).
bool overlap(std::int64_t a0, std::int64_t a1, std::int64_t b0, std::int64_t b1) { return a0 < b1 && b0 < a1; }

}  // namespace

AcousticChannel::AcousticChannel(ModemParams params, std::uint64_t seed) : params_(params), random_(seed) {}

int AcousticChannel::add_modem(const std::string& name, Position at) {
  modems_.push_back(Modem{name, at});
  return static_cast<int>(modems_.size()) - 1;
}

void AcousticChannel::move(int modem, Position at) { modems_.at(static_cast<std::size_t>(modem)).at = at; }

bool AcousticChannel::transmitting(int modem, std::int64_t now_ns) const {
  const Modem& m = modems_.at(static_cast<std::size_t>(modem));
  return m.tx_start_ns <= now_ns && now_ns < m.tx_end_ns;
}

AcousticChannel::Sent AcousticChannel::send(int from, int to, std::vector<std::uint8_t> payload, std::int64_t now_ns) {
  const auto n = static_cast<int>(modems_.size());
  if (from < 0 || from >= n || (to != kBroadcast && (to < 0 || to >= n || to == from))) return Sent::kNoSuchModem;
  if (payload.size() > static_cast<std::size_t>(params_.max_packet_bytes)) return Sent::kTooLong;
  if (transmitting(from, now_ns)) return Sent::kBusy;
  Modem& sender = modems_[static_cast<std::size_t>(from)];
  const std::int64_t air_ns = params_.air_time_ns(payload.size());
  sender.tx_start_ns = now_ns;
  sender.tx_end_ns = now_ns + air_ns;
  ++counters_.sent;
  // Half duplex: what the sender was hearing, or is about to hear, while it sends is lost to it.
  for (Reception& r : receptions_) {
    if (r.receiver == from && overlap(r.start_ns, r.end_ns, sender.tx_start_ns, sender.tx_end_ns)) r.deaf = true;
  }
  auto tx = std::make_shared<const Transmission>(Transmission{from, to, std::move(payload), now_ns});
  for (int k = 0; k < n; ++k) {
    if (k == from) continue;
    const bool addressed = to == kBroadcast || to == k;
    const Modem& receiver = modems_[static_cast<std::size_t>(k)];
    const double range = distance_m(sender.at, receiver.at);
    if (range > params_.range_m) {
      if (addressed) ++counters_.out_of_range;
      continue;
    }
    const auto delay_ns = static_cast<std::int64_t>(std::llround(range / params_.sound_speed_mps * 1e9));
    Reception r{tx, k, now_ns + delay_ns, now_ns + delay_ns + air_ns, range, addressed, false};
    // Every reception in range interferes; only the addressed ones draw their fate.
    if (addressed) r.lost = std::uniform_real_distribution<double>(0.0, 1.0)(random_) < params_.loss_at(range);
    r.deaf = overlap(r.start_ns, r.end_ns, receiver.tx_start_ns, receiver.tx_end_ns);
    for (Reception& other : receptions_) {
      if (other.receiver == k && overlap(r.start_ns, r.end_ns, other.start_ns, other.end_ns)) {
        other.collided = true;
        r.collided = true;
      }
    }
    receptions_.push_back(std::move(r));
  }
  return Sent::kSent;
}

std::vector<Delivery> AcousticChannel::advance(std::int64_t now_ns) {
  const auto ended_from = std::stable_partition(receptions_.begin(), receptions_.end(),
                                                [&](const Reception& r) { return r.end_ns > now_ns; });
  std::vector<Reception> ended(std::make_move_iterator(ended_from), std::make_move_iterator(receptions_.end()));
  receptions_.erase(ended_from, receptions_.end());
  std::stable_sort(ended.begin(), ended.end(), [](const Reception& a, const Reception& b) {
    return a.end_ns != b.end_ns ? a.end_ns < b.end_ns : a.receiver < b.receiver;
  });
  std::vector<Delivery> out;
  for (const Reception& r : ended) {
    if (!r.addressed) continue;
    if (r.deaf) {
      ++counters_.half_duplex;
    } else if (r.collided) {
      ++counters_.collided;
    } else if (r.lost) {
      ++counters_.lost;
    } else {
      ++counters_.delivered;
      out.push_back(Delivery{r.tx->from, r.receiver, r.tx->payload, r.tx->start_ns, r.end_ns, r.range_m});
    }
  }
  return out;
}

}  // namespace devre::comms_core
