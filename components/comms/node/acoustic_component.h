#pragma once
// acoustic: the water between the acoustic modems of a scenario (comms/acoustic_channel.h).
//   reads   comms/acoustic_tx (comms::AcousticPacket): what each modem is asked to send
//           sim/state (sim::State): the vehicle, for the modems that follow it
//   writes  comms/acoustic_rx (comms::AcousticReception): what each modem received, stamped
//           with the arrival of its last bit
//   params  rate_hz   its step [Hz], default 100, (0, 1000]: a packet arrives within a step of
//                     range / c plus its air time
//           modems    each modem by name: {follows: sim/state} (on the vehicle) or
//                     {position_m: [x, y, z]} (fixed in {E}: the surface station, a buoy)
//           modem     the channel: range, bit rate, packet size, losses (read_modem)
// A packet the channel cannot take (an unknown modem, too long, its modem still sending) is
// rejected and counted, never sent.

#include <map>
#include <optional>

#include "comms/acoustic_channel.h"
#include "devre/runtime/node.h"

namespace devre {

class AcousticComponent final : public Component {
  DEVRE_NODE_HOOKS;

 private:
  std::optional<comms_core::AcousticChannel> channel_;
  std::map<std::string, int> ids_;     // modem name -> the channel's id
  std::vector<int> on_vehicle_;        // the modems that follow sim/state
  std::int64_t last_send_ns_ = 0;      // no packet goes into the water before one already there
  Reader<comms::AcousticPacket> tx_in_;
  Reader<sim::State> state_in_;
  Writer<comms::AcousticReception> rx_out_;
};

}  // namespace devre
