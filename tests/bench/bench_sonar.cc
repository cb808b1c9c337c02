// bench_sonar: rays per second of the exact GridTracer and of the BruteForceMarcher reference on the
// same rays, and sonar readings per second, over a generated 4096 x 4096 world (0.1 m cells,
// 409.6 m square; seeded): a rolling basin 3..35 m deep from four octaves of value noise, islands
// where it rises above the surface, 300 walls (some reaching the surface) and 3000 pillars.
// Rays start at random points in the water, at random azimuths, 10 degrees up to 60 degrees down,
// with max range uniform in 5..100 m. One thread.
//
//   bench_sonar --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// items_per_second is rays (or readings) per second; the last lines give the GridTracer's speed-up
// over the marcher, single rays and batches (medians when repeated).

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "world/ray_tracer.h"
#include "world/sonar.h"

namespace devre::world {
namespace {

constexpr int kSide = 4096;
constexpr double kResolution_m = 0.1;
constexpr std::size_t kRays = 1 << 16;

// Value noise: a random lattice every `period` cells, bilinear in between.
void add_octave(std::vector<float>& depth_m, std::mt19937_64& rng, int period, float amplitude_m) {
  const int n = kSide / period + 2;
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::vector<float> lattice(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
  for (float& v : lattice) v = unit(rng);
  const auto at = [&](int r, int c) {
    return lattice[static_cast<std::size_t>(r) * static_cast<std::size_t>(n) + static_cast<std::size_t>(c)];
  };
  for (int r = 0; r < kSide; ++r) {
    const int lr = r / period;
    const float fr = static_cast<float>(r % period) / static_cast<float>(period);
    for (int c = 0; c < kSide; ++c) {
      const int lc = c / period;
      const float fc = static_cast<float>(c % period) / static_cast<float>(period);
      const float top = at(lr, lc) + (at(lr, lc + 1) - at(lr, lc)) * fc;
      const float bottom = at(lr + 1, lc) + (at(lr + 1, lc + 1) - at(lr + 1, lc)) * fc;
      depth_m[static_cast<std::size_t>(r) * kSide + static_cast<std::size_t>(c)] +=
          amplitude_m * (top + (bottom - top) * fr);
    }
  }
}

HeightMap make_world(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<float> depth_m(static_cast<std::size_t>(kSide) * kSide, 19.0f);
  add_octave(depth_m, rng, 512, 16.0f);
  add_octave(depth_m, rng, 128, 5.0f);
  add_octave(depth_m, rng, 32, 1.5f);
  add_octave(depth_m, rng, 8, 0.3f);
  std::uniform_int_distribution<int> cell(0, kSide - 1);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  const auto set = [&](int r, int c, float d) {
    if (r >= 0 && c >= 0 && r < kSide && c < kSide)
      depth_m[static_cast<std::size_t>(r) * kSide + static_cast<std::size_t>(c)] = d;
  };
  for (int k = 0; k < 300; ++k) {  // walls: quays, breakwaters, ledges
    const int r0 = cell(rng), c0 = cell(rng);
    const bool along_rows = unit(rng) < 0.5f;
    const int length = 20 + static_cast<int>(unit(rng) * 400.0f);
    const int width = 1 + static_cast<int>(unit(rng) * 30.0f);
    const float d = unit(rng) < 0.4f ? -1.0f : 2.0f + 12.0f * unit(rng);
    for (int i = 0; i < length; ++i) {
      for (int j = 0; j < width; ++j) set(along_rows ? r0 + j : r0 + i, along_rows ? c0 + i : c0 + j, d);
    }
  }
  for (int k = 0; k < 3000; ++k) {  // pillars, 1 to 3 cells
    const int r0 = cell(rng), c0 = cell(rng);
    const int size = 1 + static_cast<int>(unit(rng) * 3.0f);
    const float d = unit(rng) < 0.5f ? -1.0f : 1.0f + 15.0f * unit(rng);
    for (int i = 0; i < size; ++i) {
      for (int j = 0; j < size; ++j) set(r0 + i, c0 + j, d);
    }
  }
  return HeightMap(kSide, kSide, kResolution_m, Vec2(kSide * kResolution_m / 2, -kSide * kResolution_m / 2),
                   std::move(depth_m));
}

std::vector<Ray> make_rays(const HeightMap& map, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> cell(0, kSide - 1);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  constexpr float kDeg = 3.14159265f / 180.0f;
  std::vector<Ray> rays;
  rays.reserve(kRays);
  while (rays.size() < kRays) {
    const int r = cell(rng), c = cell(rng);
    const float bottom_m = map.depth_cell_m(r, c);
    if (bottom_m < 1.0f) continue;  // origins in water at least 1 m deep
    const Vec2 p = map.cell_center_E_m(r, c);
    const float azimuth = 360.0f * kDeg * unit(rng);
    const float down = (-10.0f + 70.0f * unit(rng)) * kDeg;  // positive = downwards
    Ray ray;
    ray.origin_E_m = {static_cast<float>(p.x()), static_cast<float>(p.y()),
                      0.5f + (bottom_m - 1.0f) * unit(rng)};
    ray.direction_E = {std::cos(down) * std::cos(azimuth), std::cos(down) * std::sin(azimuth),
                       std::sin(down)};
    ray.max_range_m = 5.0f + 95.0f * unit(rng);
    rays.push_back(ray);
  }
  return rays;
}

struct Fixture {
  HeightMap map = make_world(20241213);
  std::vector<Ray> rays = make_rays(map, 99);
  GridTracer grid{map};
  BruteForceMarcher brute{map};
};

const Fixture& fixture() {
  static const std::unique_ptr<Fixture> f = [] {
    auto made = std::make_unique<Fixture>();
    // Context for the figures: how many rays hit, and how often the marcher disagrees (slivers).
    int hits = 0, disagree = 0;
    constexpr int kCheck = 4000;
    for (int i = 0; i < kCheck; ++i) {
      const RayHit a = made->grid.trace(made->rays[static_cast<std::size_t>(i)]);
      const RayHit b = made->brute.trace(made->rays[static_cast<std::size_t>(i)]);
      hits += a.hit;
      disagree += a.hit != b.hit ||
                  (a.hit && static_cast<double>(std::abs(a.distance_m - b.distance_m)) > kResolution_m);
    }
    std::printf(
        "world %dx%d at %.1f m, %d mip levels; of %d rays %d hit; marcher (step %.4f m) disagrees on %d\n",
        kSide, kSide, kResolution_m, made->grid.levels(), kCheck, hits, made->brute.step_m(), disagree);
    return made;
  }();
  return *f;
}

template <typename Tracer>
void trace_rays(benchmark::State& state, const Tracer& tracer) {
  const std::vector<Ray>& rays = fixture().rays;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(tracer.trace(rays[i]));
    i = (i + 1) & (kRays - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void BM_GridTracer(benchmark::State& state) {
  trace_rays(state, fixture().grid);
}

// The same rays through trace_batch() in batches of state.range(0) (the AVX2 kernel where the CPU
// has it; a sonar reading is one batch of its cone's rays).
void BM_GridTracerBatch(benchmark::State& state) {
  const Fixture& f = fixture();
  const std::size_t batch = static_cast<std::size_t>(state.range(0));
  std::vector<RayHit> hits(batch);
  std::size_t i = 0;
  for (auto _ : state) {
    f.grid.trace_batch(f.rays.data() + i, hits.data(), batch);
    benchmark::DoNotOptimize(hits.data());
    benchmark::ClobberMemory();
    i = (i + batch) & (kRays - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * batch));
  state.SetLabel(f.grid.vectorised() ? "avx2" : "scalar");
}
void BM_BruteForceMarcher(benchmark::State& state) {
  trace_rays(state, fixture().brute);
}

// Whole sonar readings: a 10 degree cone of 1 + 3 x 8 rays, 50 m range, from the rays' origins.
void BM_SonarReading(benchmark::State& state) {
  const Fixture& f = fixture();
  Transducer t;
  t.aperture_deg = 10.0;
  t.max_range_m = 50.0;
  const SonarBeam beam(t, ConeSampling{3, 8});
  std::size_t i = 0;
  Pose pose;
  for (auto _ : state) {
    const Ray& ray = f.rays[i];
    pose.r_E_m = ray.origin_E_m.cast<double>();
    pose.theta_rad = Eigen::Vector3d(
        0.0, -std::asin(static_cast<double>(ray.direction_E.z())),
        std::atan2(static_cast<double>(ray.direction_E.y()), static_cast<double>(ray.direction_E.x())));
    benchmark::DoNotOptimize(beam.measure(f.grid, pose));
    i = (i + 1) & (kRays - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["rays_per_reading"] = beam.ray_count();
}

BENCHMARK(BM_GridTracer);
BENCHMARK(BM_GridTracerBatch)->Arg(25)->Arg(1024);
BENCHMARK(BM_BruteForceMarcher);
BENCHMARK(BM_SonarReading);

// Console output as usual, plus the items/s of each benchmark (the median when repeated).
class SpeedupReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      const auto it = run.counters.find("items_per_second");
      if (it == run.counters.end()) continue;
      const bool single = run.run_type == Run::RT_Iteration && run.repetitions <= 1;
      const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
      if (single || median) items_per_second_[run.run_name.str()] = it->second.value;
    }
  }
  double get(const std::string& name) const {
    const auto it = items_per_second_.find(name);
    return it == items_per_second_.end() ? 0.0 : it->second;
  }

 private:
  std::map<std::string, double> items_per_second_;
};

}  // namespace
}  // namespace devre::world

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  devre::world::SpeedupReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const double brute = reporter.get("BM_BruteForceMarcher");
  for (const char* name : {"BM_GridTracer", "BM_GridTracerBatch/25", "BM_GridTracerBatch/1024"}) {
    const double rays_per_s = reporter.get(name);
    if (rays_per_s > 0.0 && brute > 0.0) {
      std::printf("%-24s %6.3g rays/s = %5.1f x BruteForceMarcher (%.3g rays/s)\n", name, rays_per_s,
                  rays_per_s / brute, brute);
    }
  }
  benchmark::Shutdown();
  return 0;
}
