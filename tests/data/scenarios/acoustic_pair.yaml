# The acoustic channel alone (acoustic_node_test): the probe plays the vehicle (its sim/state)
# and both modems' users. The surface station 1500 m from where the vehicle starts: 1 s of water.
name: acoustic_pair
seed: 3
mode: virtual
components:
  acoustic:
    rate_hz: 100
    modems:
      garbi: {follows: sim/state}
      surface: {position_m: [0, 0, 0]}
    modem: {loss_near: 0, loss_far: 0}   # the losses are the core's test's (acoustic_channel_test)
