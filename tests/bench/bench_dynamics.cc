// Vehicle dynamics core: the cost of one RK4 step of the full GARBI model (four evaluations of eq. 2
// and 4 plus the acceleration at the new state, propeller limits, angle normalisation) and, as the
// same-run baseline, one evaluation of eq. 2. Target: <= 500 ns per step on one core.
//
//   build-dyn/tests/bench/bench_dynamics --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cmath>

#include "dynamics/vehicle_model.h"

namespace devre::dynamics {
namespace {

const VehicleModel& garbi() {
  static const VehicleModel model(load_vehicle_file(DEVRE_SOURCE_DIR "/scenarios/vehicles/garbi.yaml"));
  return model;
}

// A moving, turning, slightly rolled and pitched vehicle, every term of eq. 1 non-zero.
DynamicsState moving_state(const VehicleModel& model) {
  Vector6d eta, nu;
  eta << 10.0, -3.0, 20.0, 0.05, -0.08, 0.7;
  nu << 1.2, 0.1, -0.05, 0.02, -0.03, 0.15;
  return model.make_state(eta, nu);
}

ThrusterVector cruise_command() {
  ThrusterVector cmd = ThrusterVector::Zero();
  cmd << 170.0, 150.0, 40.0, -35.0, 0.0, 0.0, 0.0, 0.0;
  return cmd;
}

void BM_Rk4Step(benchmark::State& bench) {
  const VehicleModel& model = garbi();
  DynamicsState s = moving_state(model);
  const ThrusterVector cmd = cruise_command();
  s.omega_radps = cmd;
  for (auto _ : bench) {
    const StepStatus status = model.step(s, cmd, 0.01);
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(s.nu.data());
    benchmark::ClobberMemory();
  }
  if (!s.nu.allFinite()) bench.SkipWithError("state diverged");
}
BENCHMARK(BM_Rk4Step);

void BM_Acceleration(benchmark::State& bench) {
  const VehicleModel& model = garbi();
  const DynamicsState s = moving_state(model);
  ThrusterVector omega = cruise_command();
  Vector6d eta = s.eta;
  for (auto _ : bench) {
    benchmark::DoNotOptimize(eta.data());  // the input is opaque: nothing is hoisted
    benchmark::DoNotOptimize(omega.data());
    Vector6d a = model.acceleration(eta, s.nu, omega);
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Acceleration);

}  // namespace
}  // namespace devre::dynamics

BENCHMARK_MAIN();
