#pragma once
// The water between acoustic modems, without DDS: who hears a packet, when, and whether it
// survives. Every modem hears every transmission within range (sound does not address); a packet
// reaches the modem it names (or every modem, broadcast) after the propagation delay, range / c,
// plus its air time, size x 8 / bit rate, and is lost
//   - beyond the range,
//   - at random, with a probability growing with range (loss_near below near_m, rising as
//     ((r - near_m) / (range_m - near_m))^loss_exponent to loss_far at range_m),
//   - to a collision: two receptions overlapping at one receiver are both lost,
//   - to half duplex: a modem transmitting hears nothing, and a packet whose reception overlaps
//     the receiver's own transmission is lost.
// Deterministic: the random losses draw from one stream seeded once, in the order of the sends
// and of the receivers' ids, so a lockstep run repeats bit for bit. Positions are taken when a
// packet is sent (a vehicle at 2 m/s moves 2.7 m during a 2 km packet's 1.3 s flight).
//
// Defaults: the order of a small AUV's modem (an EvoLogics S2C R 18/34 data sheet: 3500 m range,
// up to 13.9 kbit/s; its instant messages carry at most 64 bytes), at a bit rate a real link
// keeps, not the peak.

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "devre/runtime/config.h"

namespace devre::comms_core {

struct ModemParams {
  double sound_speed_mps = 1500.0;
  double range_m = 3500.0;       // nothing arrives beyond
  double bit_rate_bps = 1000.0;  // what a link keeps over kilometres (the data sheet's 13.9 kbit/s is its peak)
  int max_packet_bytes = 64;
  double near_m = 500.0;         // within it, loss_near
  double loss_near = 0.01;
  double loss_far = 0.5;         // at range_m
  double loss_exponent = 2.0;

  // The loss probability at `range` [m] (1 beyond range_m).
  double loss_at(double range) const;
  // The time a packet of `bytes` takes to send [ns].
  std::int64_t air_time_ns(std::size_t bytes) const;
};

// A scenario's `modem:` section (every key optional, the defaults above); ConfigError names the
// file, line and key of a bad value.
ModemParams read_modem(const ConfigNode& node);

struct Position {
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;  // {E}, z down
};

inline constexpr int kBroadcast = -1;

struct Delivery {
  int from = 0;
  int to = 0;                    // the modem that received it
  std::vector<std::uint8_t> payload;
  std::int64_t sent_ns = 0;      // the transmission's start
  std::int64_t received_ns = 0;  // its last bit at `to`: sent + range / c + air time
  double range_m = 0.0;          // between the two when it was sent
};

struct ChannelCounters {
  std::uint64_t sent = 0;
  std::uint64_t delivered = 0;
  std::uint64_t out_of_range = 0;
  std::uint64_t lost = 0;         // at random (range-dependent)
  std::uint64_t collided = 0;
  std::uint64_t half_duplex = 0;  // arrived while the receiver was transmitting
};

class AcousticChannel {
 public:
  AcousticChannel(ModemParams params, std::uint64_t seed);

  // A modem named `name`; returns its id (0, 1, ... in the order added).
  int add_modem(const std::string& name, Position at = {});
  void move(int modem, Position at);
  std::size_t modems() const { return modems_.size(); }
  const std::string& name(int modem) const { return modems_.at(static_cast<std::size_t>(modem)).name; }
  const ModemParams& params() const { return params_; }

  enum class Sent { kSent, kBusy, kTooLong, kNoSuchModem };
  // Starts a transmission from `from` to `to` (or kBroadcast) at `now_ns`. kBusy while `from`
  // is still transmitting its last packet.
  Sent send(int from, int to, std::vector<std::uint8_t> payload, std::int64_t now_ns);
  // Whether `modem` is transmitting at `now_ns`.
  bool transmitting(int modem, std::int64_t now_ns) const;

  // Every packet whose last bit has arrived by `now_ns`, in the order of arrival (then of the
  // receivers' ids). A reception is decided once it has ended: nothing sent at `now_ns` or later
  // can overlap it.
  std::vector<Delivery> advance(std::int64_t now_ns);

  const ChannelCounters& counters() const { return counters_; }

 private:
  struct Modem {
    std::string name;
    Position at;
    std::int64_t tx_start_ns = 0, tx_end_ns = 0;  // its latest transmission, [start, end)
  };
  struct Transmission {
    int from, to;
    std::vector<std::uint8_t> payload;
    std::int64_t start_ns;
  };
  // One transmission as one other modem hears it, over [start_ns, end_ns).
  struct Reception {
    std::shared_ptr<const Transmission> tx;
    int receiver;
    std::int64_t start_ns, end_ns;
    double range_m;
    bool addressed;  // the packet is for this receiver
    bool lost;       // drawn at the send (addressed receptions only)
    bool collided = false, deaf = false;
  };

  ModemParams params_;
  std::mt19937_64 random_;
  std::vector<Modem> modems_;
  std::vector<Reception> receptions_;  // not yet decided
  ChannelCounters counters_;
};

}  // namespace devre::comms_core
