// Ray-query throughput of the raytrace engine against raw Embree (issue 3's benchmark):
//   BM_EngineVsRawEmbree  one run: the same rays, on the same scene (the default vaned baffle),
//                         through plain rtcIntersect1 (rays pre-converted to Embree's layout) and
//                         through Scene::intersect (double API, part, refined distance, unit normal);
//                         counters embree_rays_per_s, engine_rays_per_s and ratio.
//   BM_EngineOccluded / BM_EngineOccludedBatch: shadow rays one by one vs rtcOccluded1M.
//   BM_ForwardPaths       forward PST paths per second at 30° (Lambertian 0.04), all threads.
// The ray set mimics the engine's: half are source rays at 30° off axis, half leave points on the
// baffle's inner surfaces in cosine-distributed directions (the scatter rays).
// Run: build-X/bench/stray_bench --benchmark_filter=Engine
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <memory>

#include "core/random.h"
#include "core/units.h"
#include "geometry/baffle_builder.h"
#include "geometry/mesh_io.h"
#include "raytrace/collimated_source.h"
#include "raytrace/material_map.h"
#include "raytrace/pst_problem.h"
#include "raytrace/scatter_frame.h"
#include "raytrace/scene.h"
#include "raytrace/simple_scatter.h"

namespace {
using namespace stray;
using namespace stray::raytrace;

const geometry::Mesh& default_baffle() {
  static const geometry::Mesh mesh = [] {
    const std::filesystem::path asset = std::filesystem::path(__FILE__).parent_path().parent_path() / "assets/baffles/starmapper_default.obj";
    if (std::filesystem::exists(asset)) return geometry::import_mesh(asset.string(), geometry::LengthUnit::mm);
    return geometry::build_baffle(geometry::baffle_spec(geometry::BafflePreset::vaned, {})).mesh;
  }();
  return mesh;
}

const Scene& default_scene() {
  static const Scene scene(default_baffle());
  return scene;
}

std::vector<Ray> engine_like_rays(std::size_t n) {
  const Scene& scene = default_scene();
  const CollimatedSource source({deg_to_rad(30.0), 0.0}, scene.vertices_m(), 0.028);
  std::vector<Ray> rays;
  Rng rng(42);
  while (rays.size() < n) {
    const Ray r = source.sample(rng);
    rays.push_back(r);
    const Hit hit = scene.intersect(r);
    if (!hit.valid()) continue;
    const Eigen::Vector3d p = r.origin_m + hit.distance_m * r.direction;
    const Eigen::Vector3d nrm = hit.normal.dot(r.direction) < 0 ? hit.normal : Eigen::Vector3d(-hit.normal);
    const Eigen::Vector3d d =
        Frame::from_normal(nrm).to_world(LambertianScatter::cosine_hemisphere(rng.uniform(), rng.uniform())).normalized();
    rays.push_back(Ray{scene.leave_surface(p, nrm, d), d});
  }
  rays.resize(n);
  return rays;
}

void BM_EngineVsRawEmbree(benchmark::State& state) {
  const Scene& scene = default_scene();
  const std::vector<Ray> rays = engine_like_rays(1 << 16);
  RawRayBatch raw(rays);
  double raw_s = 0, engine_s = 0;
  std::size_t hits_raw = 0, hits_engine = 0, rounds = 0;
  using clock = std::chrono::steady_clock;
  for (auto _ : state) {
    const auto t0 = clock::now();
    hits_raw += scene.raw_intersect_all(raw);
    const auto t1 = clock::now();
    for (const Ray& r : rays) hits_engine += scene.intersect(r).valid();
    const auto t2 = clock::now();
    raw_s += std::chrono::duration<double>(t1 - t0).count();
    engine_s += std::chrono::duration<double>(t2 - t1).count();
    ++rounds;
  }
  if (hits_raw != hits_engine) state.SkipWithError("engine and raw Embree disagree on hits");
  const double n = static_cast<double>(rays.size() * rounds);
  state.counters["embree_rays_per_s"] = n / raw_s;
  state.counters["engine_rays_per_s"] = n / engine_s;
  state.counters["ratio"] = raw_s / engine_s;
  state.counters["hit_fraction"] = static_cast<double>(hits_raw) / n;
  state.SetItemsProcessed(static_cast<std::int64_t>(2 * n));
}
BENCHMARK(BM_EngineVsRawEmbree)->Unit(benchmark::kMillisecond)->MinTime(1.0);

std::vector<Ray> shadow_rays(std::size_t n) {
  std::vector<Ray> rays = engine_like_rays(n);
  for (Ray& r : rays) r.tfar_m = 0.05;
  return rays;
}

void BM_EngineOccluded(benchmark::State& state) {
  const Scene& scene = default_scene();
  const std::vector<Ray> rays = shadow_rays(1 << 14);
  std::size_t blocked = 0;
  for (auto _ : state)
    for (const Ray& r : rays) blocked += scene.occluded(r);
  benchmark::DoNotOptimize(blocked);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * rays.size()));
}
BENCHMARK(BM_EngineOccluded)->Unit(benchmark::kMillisecond);

void BM_EngineOccludedBatch(benchmark::State& state) {
  const Scene& scene = default_scene();
  const std::vector<Ray> rays = shadow_rays(1 << 14);
  std::vector<std::uint8_t> blocked(rays.size());
  const std::size_t batch = static_cast<std::size_t>(state.range(0));
  for (auto _ : state)
    for (std::size_t i = 0; i < rays.size(); i += batch)
      scene.occluded_batch(std::span<const Ray>(rays).subspan(i, std::min(batch, rays.size() - i)),
                           std::span<std::uint8_t>(blocked).subspan(i));
  benchmark::DoNotOptimize(blocked.data());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * rays.size()));
}
BENCHMARK(BM_EngineOccludedBatch)->Arg(16)->Arg(256)->Unit(benchmark::kMillisecond);

void BM_ForwardPaths(benchmark::State& state) {
  const Scene& scene = default_scene();
  PstProblem problem;
  problem.scene = &scene;
  problem.materials = assign_materials({parse_material_rule("*=lambertian:0.04", "bench")}, scene.part_names());
  problem.receiver = Receiver::exit_aperture(0.028);
  PstOptions options;
  options.paths_per_angle = 50'000;
  const std::vector<SourceDirection> dirs = {{deg_to_rad(30.0), 0.0}};
  for (auto _ : state) benchmark::DoNotOptimize(compute_pst(problem, dirs, PstMethod::forward, options));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * options.paths_per_angle));
}
BENCHMARK(BM_ForwardPaths)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
