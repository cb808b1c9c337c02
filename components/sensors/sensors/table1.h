#pragma once
// Table 1 of the paper: the measured error (mean, standard deviation) of each of GARBI's sensors.
// The one source of these numbers: the virtual sensors add this error, navigation removes the
// mean and weighs each sensor by its sigma, the sonar noise defaults to it.

namespace devre::table1 {

struct Error {
  double mean;
  double sigma;
};

inline constexpr Error kCompass1{2.9, 2.7133};              // [deg]
inline constexpr Error kCompass2{-2.14, 4.14};              // [deg]
inline constexpr Error kSpeedometer{-0.02357, 0.02765};     // [m/s]
inline constexpr Error kDepthSensor{0.06767, 0.03336};      // [m] of depth
inline constexpr Error kPressureSensor{0.006767, 0.003336}; // [bar] (the air bottle)
inline constexpr Error kSonar{0.0, 0.057};                  // [m]

}  // namespace devre::table1
