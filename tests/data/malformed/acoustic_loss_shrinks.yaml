# expect: 10 components.acoustic.modem.loss_far
name: acoustic_loss_shrinks
mode: virtual
components:
  acoustic:
    modems:
      garbi: {follows: sim/state}
      surface: {position_m: [0, 0, 0]}
    modem:
      loss_far: 0.001
