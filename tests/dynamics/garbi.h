#pragma once
// GARBI's parameters as shipped (scenarios/vehicles/garbi.yaml), for the dynamics tests.

#include <filesystem>

#include "dynamics/vehicle_params.h"

namespace devre::dynamics {

inline VehicleParams garbi() {
  return load_vehicle_file(std::filesystem::path(DEVRE_SOURCE_DIR) / "scenarios/vehicles/garbi.yaml");
}

}  // namespace devre::dynamics
