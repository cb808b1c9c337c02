// A step must not touch the heap: global operator new is replaced in this test binary by one that
// counts, and 1000 steps of the full model must not move the count.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "dynamics/vehicle_model.h"

namespace {

std::atomic<long> g_allocations{0};

void* counted_alloc(std::size_t size, std::size_t alignment) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (size == 0) size = 1;
  void* p = alignment <= alignof(std::max_align_t)
                ? std::malloc(size)
                : std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

}  // namespace

void* operator new(std::size_t size) {
  return counted_alloc(size, 0);
}
void* operator new[](std::size_t size) {
  return counted_alloc(size, 0);
}
void* operator new(std::size_t size, std::align_val_t a) {
  return counted_alloc(size, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return counted_alloc(size, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}

namespace devre::dynamics {
namespace {

TEST(VehicleModel, StepDoesNotAllocate) {
  VehicleParams p = load_vehicle_file(DEVRE_SOURCE_DIR "/scenarios/vehicles/garbi.yaml");
  p.current_E_mps = Eigen::Vector3d(0.2, 0.1, 0.0);  // every branch of the model
  const VehicleModel model(p);
  Vector6d eta;
  eta << 0, 0, 10, 0.1, -0.1, 0.4;
  DynamicsState s = model.make_state(eta);
  ThrusterVector cmd = ThrusterVector::Zero();

  // The counter works (a direct call cannot be elided like a new-expression).
  const long probe = g_allocations.load();
  ::operator delete(::operator new(64));
  ASSERT_EQ(g_allocations.load(), probe + 1);

  const long before = g_allocations.load();
  int failures = 0;
  for (int i = 0; i < 1000; ++i) {
    cmd(0) = 200.0 * std::sin(0.01 * i);  // saturating and slewing as well
    cmd(1) = 150.0;
    cmd(2) = -60.0;
    cmd(3) = 60.0 * std::cos(0.02 * i);
    failures += model.step(s, cmd, 0.01) == StepStatus::kOk ? 0 : 1;
    failures += model.acceleration(s.eta, s.nu, s.omega_radps).allFinite() ? 0 : 1;
  }
  const long after = g_allocations.load();
  EXPECT_EQ(after - before, 0);
  EXPECT_EQ(failures, 0);
}

}  // namespace
}  // namespace devre::dynamics
