#include "emulator_setup.h"

#include <cmath>

#include "devre/runtime/scenario.h"
#include "devre/units.h"
#include "dynamics/vehicle_params.h"
#include "sensors/table1.h"

namespace devre {

hardware::EmulatorOptions emulator_options(const Scenario& scenario) {
  hardware::EmulatorOptions o;
  o.vehicle = dynamics::load_vehicle(scenario.require_vehicle("emulate"));
  o.seed = scenario.seed_for("emulator");
  o.water.water_density_kgm3 = o.vehicle.water_density_kgm3;
  o.water.gravity_mps2 = o.vehicle.gravity_mps2;
  for (const auto& i : scenario.instances()) {
    if (i.kind == "dynamics" && i.section.has("initial_position_m")) {
      const auto p = i.section.numbers("initial_position_m", 3);
      o.initial_eta.head<3>() << p[0], p[1], p[2];
    }
    if (i.kind == "dynamics" && i.section.has("initial_orientation_deg")) {
      const auto a = i.section.numbers("initial_orientation_deg", 3);
      o.initial_eta.tail<3>() << deg_to_rad(a[0]), deg_to_rad(a[1]), deg_to_rad(a[2]);
    }
    if (!i.section.has("driver")) continue;
    if (i.role == Role::kActuator) {
      o.thrusters = hardware::parse_driver(i.section.child("driver"), hardware::DeviceKind::kThrusters);
      continue;
    }
    hardware::EmulatedSensor s;
    s.name = i.name;
    if (i.kind == "compass") {
      s.kind = hardware::DeviceKind::kCompass;
      const auto e = i.name == "compass2" ? devre::table1::kCompass2 : devre::table1::kCompass1;
      s.error_mean = e.mean;
      s.error_sigma = e.sigma;
    } else if (i.kind == "speed") {
      s.kind = hardware::DeviceKind::kSpeed;
      s.error_mean = devre::table1::kSpeedometer.mean;
      s.error_sigma = devre::table1::kSpeedometer.sigma;
    } else if (i.kind == "depth") {
      s.kind = hardware::DeviceKind::kDepth;
      s.error_mean = devre::table1::kDepthSensor.mean;
      s.error_sigma = devre::table1::kDepthSensor.sigma;
    } else if (i.kind == "bottle") {
      s.kind = hardware::DeviceKind::kBottle;
      s.error_mean = devre::table1::kPressureSensor.mean;
      s.error_sigma = devre::table1::kPressureSensor.sigma;
      s.rate_hz = 1.0;
    } else if (i.kind == "leak") {
      s.kind = hardware::DeviceKind::kLeak;
      s.rate_hz = 1.0;
    } else {
      continue;  // the component refuses a driver it does not have
    }
    s.driver = hardware::parse_driver(i.section.child("driver"), s.kind);
    if (i.section.has("rate_hz")) s.rate_hz = i.section.number("rate_hz", Range::positive());
    o.sensors.push_back(std::move(s));
  }
  if (const auto v = scenario.vehicle()) {
    if (auto hull = v->find("hull")) o.hull_volume_m3 = hull->number_or("volume_m3", 0.0);
    if (auto bottle = v->find("bottle")) {
      o.bottle_volume_m3 = bottle->number_or("volume_m3", 1.0, Range::positive());
      o.initial_bottle_bar = bottle->number_or("initial_pressure_bar", 200.0);
    }
  }
  return o;
}

}  // namespace devre
