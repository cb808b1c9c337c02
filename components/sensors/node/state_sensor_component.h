#pragma once
// The virtual state sensors of Table 1, one component (and one DDS participant) per sensor.
//
//   kind      writes               model
//   compass   sensors/compass      heading = yaw + error                      [deg]
//   speed     sensors/water_speed  speed through water along x, dead zone      [m/s]
//   depth     sensors/depth        absolute pressure of depth + error          [bar]
//   bottle    sensors/bottle       servo-pressurised hull's bottle + error     [bar]
//   leak      sensors/leak         water inside the hull: the simulated hull is dry (a fault
//                                  `wrong` with value 1 makes it leak)            [0 dry, 1 wet]
//
//   reads   sim/state (the simulator's truth), system/sources (the selection in force),
//           system/faults (faults injected at run time, `devre fault`)
//   params  rate_hz            publication rate [Hz] (compass, speed, depth 10; bottle 1)
//           error_mean_<unit>  error mean (Table 1 defaults; unit deg, mps or bar as the kind)
//           error_sigma_<unit> error standard deviation, >= 0
//           error_mean_m / error_sigma_m (depth: an error in metres of depth)
//           dead_zone_mps      speed: no response below this true speed, default 0.05
//           atmospheric_pressure_bar, water_density_kgm3, gravity_mps2 (depth, bottle; default:
//                              the vehicle file's water, the one source of hydrostatics)
//           hull_volume_m3, bottle_volume_m3, initial_pressure_bar (bottle; default: the
//                              vehicle file's hull and bottle sections)
//           driver             the physical sensor's driver (bridge/hardware/hardware/driver.h:
//                              port, baud, sentence, transducer, timeout_s), required for
//                              source: real
// Each sensor draws its errors from its own stream, seeded from the scenario seed and its name.
// The component is both the virtual sensor and, with a driver, the physical one: while its
// source in force is `virtual` it publishes the model (SOURCE_VIRTUAL); while `real`, what the
// driver decodes from the device, stamped at arrival (SOURCE_REAL); both under the sensor's name,
// so that `devre source compass1 virtual` swaps one for the other without a restart. The driver's
// port is opened when the sensor is first real and kept open after; on a swap to real the
// virtual twin goes on until the device's first sample (no gap longer than one period).

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>

#include "devre/runtime/node.h"
#include "devre/runtime/sources.h"
#include "device_driver.h"
#include "faults/faults.h"
#include "sensors/sensor_models.h"

namespace devre {

class StateSensorComponent final : public Component {
  DEVRE_NODE_HOOKS;
  enum class Kind { kCompass, kSpeed, kDepth, kBottle, kLeak };
  explicit StateSensorComponent(Kind kind) : kind_(kind) {}
  void shutdown() override;

  double error_mean() const { return error_mean_; }
  double error_sigma() const { return error_sigma_; }

 private:
  void publish(Context& ctx, const sim::State& state);
  void publish_real(Context& ctx);
  void follow_sources(Context& ctx);

  Kind kind_;
  double error_mean_ = 0.0;
  double error_sigma_ = 0.0;
  double dead_zone_mps_ = 0.05;
  sensors_core::Hydrostatics hydro_;
  double hull_volume_m3_ = 0.0, bottle_volume_m3_ = 0.0, initial_bottle_bar_ = 0.0;
  std::uint64_t seed_ = 0;

  std::string name_;
  std::optional<sensors_core::ErrorSource> error_;
  std::optional<sensors_core::BottleModel> bottle_;
  std::optional<SourceFollower> source_;
  Reader<sim::State> state_;
  Reader<system::SourceSelection> sources_;
  // The sensor's topic, written under one identity (virtual or real): the measured value in the
  // topic's unit (deg, m/s, bar).
  class Output {
   public:
    void open(Context& ctx, Kind kind, common::Source source);
    void write(double value, std::int64_t stamp_ns);

   private:
    Kind kind_ = Kind::kCompass;
    Writer<sensors::Heading> compass_;
    Writer<sensors::WaterSpeed> speed_;
    Writer<sensors::Pressure> depth_;
    Writer<sensors::BottlePressure> bottle_;
    Writer<sensors::Leak> leak_;
  };
  // A reading to its topic through the scenario's faults of this sensor (faults/faults.h).
  void emit(Context& ctx, Output& out, double value, std::int64_t stamp_ns);
  // Faults injected or cleared at run time: the newest system/faults list's entries of this sensor.
  void follow_faults(Context& ctx);
  faults::Device fault_class_ = faults::Device::kReadings;
  Reader<system::FaultList> faults_in_;
  std::int64_t faults_stamp_ns_ = std::numeric_limits<std::int64_t>::min();
  faults::ReadingFaults faults_;
  std::vector<faults::ReadingFaults::Out> fault_out_;
  const faults::Fault* fault_in_force_ = nullptr;
  Output virtual_out_;
  // The physical sensor: its driver and its writer (SOURCE_REAL).
  std::optional<hardware::DriverConfig> driver_config_;
  std::unique_ptr<SensorDriver> driver_;
  Output real_out_;
  bool awaiting_real_ = false;  // switched from virtual to real, no device sample yet
  // The stamps of each twin's last published sample, and the samples dropped or restamped at swaps.
  std::int64_t last_real_ns_ = std::numeric_limits<std::int64_t>::min();
  std::int64_t last_virtual_ns_ = std::numeric_limits<std::int64_t>::min();
  std::uint64_t out_of_order_ = 0;
  std::int64_t next_publish_ns_ = 0;
  std::int64_t period_ns_ = 0;
  std::int64_t activated_ns_ = 0;
  bool stale_reported_ = false;
};

}  // namespace devre
