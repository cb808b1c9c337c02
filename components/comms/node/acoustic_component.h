#pragma once
// acoustic: the water between the acoustic modems of a scenario (comms/acoustic_channel.h).
//   reads   comms/acoustic_tx (comms::AcousticPacket): what each modem is asked to send
//           sim/state (sim::State): the vehicle, for the modems that follow it
//   writes  comms/acoustic_rx (comms::AcousticReception): what each modem received, stamped
//           with the arrival of its last bit
//   In a fleet a vehicle's modem ({vehicle: alpha}) follows alpha/sim/state, sends what comes on
//   alpha/comms/acoustic_tx and delivers on alpha/comms/acoustic_rx; a fixed modem (the surface
//   station) uses the topics as declared.
//   params  rate_hz   its step [Hz], default 100, (0, 1000]: a packet arrives within a step of
//                     range / c plus its air time
//           modems    each modem by name: {follows: sim/state} (on the vehicle), {vehicle: NAME}
//                     (on a fleet's vehicle), or
//                     {position_m: [x, y, z]} (fixed in {E}: the surface station, a buoy)
//           modem     the channel: range, bit rate, packet size, losses (read_modem)
// A packet the channel cannot take (an unknown modem, too long, its modem still sending) is
// rejected and counted, never sent.

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "comms/acoustic_channel.h"
#include "devre/runtime/node.h"

namespace devre {

class AcousticComponent final : public Component {
  DEVRE_NODE_HOOKS;

 private:
  std::optional<comms_core::AcousticChannel> channel_;
  std::map<std::string, int> ids_;     // modem name -> the channel's id
  // The modems whose user speaks on one set of topics: a fleet's vehicle's own (by its name), or
  // the topics as declared ("": the surface station, a one-vehicle scenario's modem).
  struct Group {
    std::set<int> modems;
    std::vector<int> on_vehicle;  // those that follow the vehicle's sim/state
    Reader<comms::AcousticPacket> tx_in;
    Reader<sim::State> state_in;
    Writer<comms::AcousticReception> rx_out;
  };
  std::map<std::string, Group> groups_;
  std::int64_t last_send_ns_ = 0;      // no packet goes into the water before one already there
};

}  // namespace devre
