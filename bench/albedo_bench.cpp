// Google Benchmark of the entrance-irradiance integral: one reference case (docs/model.md §2,
// H = 500 km, φ = 22.5°, Sun at (0°, 20°)) at the default 0.2° step, with a constant map, with a
// 180 × 288 map lookup, and with the (θ, ψ) spectrum needed for a PST convolution.
#include <benchmark/benchmark.h>

#include <oneapi/tbb/task_arena.h>

#include "albedo/albedo_scene.h"
#include "albedo/entrance_irradiance.h"
#include "albedo/synthetic_grid.h"
#include "core/units.h"

namespace {
using namespace stray;
using namespace stray::albedo;

const AlbedoScene& reference_scene() {
  static const AlbedoScene s = orbit_frame_scene(kEarthRadiusM, 500e3, deg_to_rad(22.5), 0.0, deg_to_rad(20.0), {});
  return s;
}

void BM_AlbedoReferenceCaseUniform(benchmark::State& state) {
  const ReflectanceGrid grid = ReflectanceGrid::constant(0.3);
  for (auto _ : state) benchmark::DoNotOptimize(entrance_irradiance(reference_scene(), grid).entrance_irradiance_w_m2);
}
BENCHMARK(BM_AlbedoReferenceCaseUniform)->Unit(benchmark::kMillisecond);

void BM_AlbedoReferenceCaseMapLookup(benchmark::State& state) {
  const ReflectanceGrid grid = synthetic_grid();
  for (auto _ : state) benchmark::DoNotOptimize(entrance_irradiance(reference_scene(), grid).entrance_irradiance_w_m2);
}
BENCHMARK(BM_AlbedoReferenceCaseMapLookup)->Unit(benchmark::kMillisecond);

void BM_AlbedoReferenceCaseSpectrum(benchmark::State& state) {
  const ReflectanceGrid grid = synthetic_grid();
  IntegrationOptions o;
  o.spectrum = true;
  o.psi_bins = 36;
  for (auto _ : state) benchmark::DoNotOptimize(entrance_irradiance(reference_scene(), grid, o).entrance_irradiance_w_m2);
}
BENCHMARK(BM_AlbedoReferenceCaseSpectrum)->Unit(benchmark::kMillisecond);

// The same on one thread (the machine is shared; this is the figure that does not depend on load).
void BM_AlbedoReferenceCaseUniformOneThread(benchmark::State& state) {
  const ReflectanceGrid grid = ReflectanceGrid::constant(0.3);
  tbb::task_arena one(1);
  for (auto _ : state)
    one.execute([&] { benchmark::DoNotOptimize(entrance_irradiance(reference_scene(), grid).entrance_irradiance_w_m2); });
}
BENCHMARK(BM_AlbedoReferenceCaseUniformOneThread)->Unit(benchmark::kMillisecond);

void BM_AlbedoReferenceCaseSpectrumOneThread(benchmark::State& state) {
  const ReflectanceGrid grid = synthetic_grid();
  IntegrationOptions o;
  o.spectrum = true;
  o.psi_bins = 36;
  tbb::task_arena one(1);
  for (auto _ : state)
    one.execute([&] { benchmark::DoNotOptimize(entrance_irradiance(reference_scene(), grid, o).entrance_irradiance_w_m2); });
}
BENCHMARK(BM_AlbedoReferenceCaseSpectrumOneThread)->Unit(benchmark::kMillisecond);

}  // namespace
