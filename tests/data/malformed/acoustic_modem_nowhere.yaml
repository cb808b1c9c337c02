# expect: 9 components.acoustic.modems.surface
name: acoustic_modem_nowhere
mode: virtual
components:
  acoustic:
    modems:
      garbi: {follows: sim/state}
      # a modem must say where it is: on the vehicle, or at a fixed position
      surface: {}
