// `stray bench [--json]`: the speed figures of issue 4, measured in one run on the default
// starmapper baffle (generated in memory by the builder, materials lambertian:0.04):
//  - embree_rays_per_s: raw rtcIntersect1 on a ray set like the engine's (collimated-source rays
//    at 10°..80° and cosine-distributed secondary rays from their first hits), one thread;
//  - engine_rays_per_s: the same rays through raytrace::Scene::intersect (double-precision API,
//    ray conversion, hit record), one thread; ratio = engine / embree;
//  - fom: 1/(rel_err²·seconds) at 20°, 30°, 45°, 60° for forward-analog, forward (NEE), adjoint
//    and adjoint-binned (an adjoint's seconds are those of one run that gives all four angles);
//  - thread_speedup: forward NEE at 30°, time on 1 thread / time on 2 threads;
//  - full_curve_seconds: adjoint curve 0:90:0.5 to 5 % relative error at every point with
//    PST ≥ 1e-9: a pilot run sizes the path count, then the full run; both are counted; the
//    whole-curve FOM (fom_full_curve) of that run against the forward methods' single-angle FOM / 181
//    (the plain adjoint: the binned one's 90° bin straddles the horizon, docs/model.md §1.11);
//  - lens: forward focal PST at 10°, 30° and 60° (paths/s, all threads) through the ideal lens
//    (f = 100 mm) and through the traced 6-element Double Gauss of assets/lenses (its barrel, mounts
//    and edges generated, materials lambertian:0.04), both with the 3° × 6° field rectangle as the
//    mask; ratio = traced / ideal per angle and over the three (issue 14 asks ≥ 0.5);
//  - lens_scatter: the same through the ideal lens without and with the default scenario's lumped
//    lens scatter (roughness:1,6+cl:300); slowdown_percent over the three angles (issue 15: ≤ 30 %);
//  - surface_scatter: the forward focal paths/s through the traced Double Gauss without and with
//    scatter on each of its surfaces (roughness:1+cl:300: aimed next-event estimation at every
//    crossing); slowdown_percent over the three angles;
//  - peak_rss_mb: the peak resident memory of the bench process (getrusage);
//  - goals: issue 16's aims against the figures above (the adjoint's whole-curve FOM over forward
//    NEE at 30°, 45° and 60°, ≥ 10; the full curve, ≤ 15 s; peak memory, ≤ 200 MB).
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <oneapi/tbb/task_arena.h>

#include "app/command_registry.h"
#include "core/log.h"
#include "core/units.h"
#include "geometry/baffle_builder.h"
#include "geometry/mesh_io.h"
#include "raytrace/adjoint_estimator.h"
#include "raytrace/material_map.h"
#include "raytrace/pst_problem.h"
#include "raytrace/scatter_frame.h"
#include "raytrace/simple_scatter.h"
#include "study/lens_setup.h"
#include "study/pst_trace.h"

namespace stray::app {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct BenchOptions {
  bool json = false;
  double scale = 1.0;  // multiplies every ray/path count
  double target_rel_err = 0.05;
  double pst_floor = 1e-9;
  std::uint64_t memory_paths = 0;  // > 0: the peak RSS of a child adjoint run of this many paths
};

std::vector<raytrace::Ray> engine_like_rays(const raytrace::Scene& scene, double exit_radius_m, std::size_t n,
                                            std::uint64_t seed) {
  std::vector<raytrace::Ray> rays;
  rays.reserve(2 * n);
  std::vector<raytrace::CollimatedSource> sources;
  for (int k = 1; k <= 8; ++k)
    sources.emplace_back(raytrace::SourceDirection{deg_to_rad(10.0 * k), 0.0}, scene.vertices_m(), exit_radius_m);
  for (std::size_t i = 0; i < n; ++i) {
    Rng rng(seed, 0xbe7c, i);
    const raytrace::Ray primary = sources[i % sources.size()].sample(rng);
    rays.push_back(primary);
    const raytrace::Hit hit = scene.intersect(primary);
    if (!hit.valid()) continue;
    const Eigen::Vector3d p = primary.origin_m + hit.distance_m * primary.direction;
    const Eigen::Vector3d nrm = hit.normal.dot(primary.direction) < 0 ? hit.normal : Eigen::Vector3d(-hit.normal);
    const raytrace::Frame frame = raytrace::Frame::from_normal(nrm);
    const Eigen::Vector3d d =
        frame.to_world(raytrace::LambertianScatter::cosine_hemisphere(rng.uniform(), rng.uniform())).normalized();
    raytrace::Ray secondary;
    secondary.origin_m = scene.leave_surface(p, nrm, d);
    secondary.direction = d;
    rays.push_back(secondary);
  }
  return rays;
}

template <typename F>
double best_of(int repeats, F&& f) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    f();
    best = std::min(best, seconds_since(t0));
  }
  return best;
}

double fom(const raytrace::PstPoint& p, double seconds) {
  const double rel = p.pst.rel_error();
  return (rel > 0 && seconds > 0) ? 1.0 / (rel * rel * seconds) : 0.0;
}

// The 3° × 6° field rectangle on the focal plane of focal length f_m: the mask of the focal benches.
geometry::FocalMask field_rectangle(double f_m) {
  return geometry::FocalMask::rectangle(f_m * std::tan(deg_to_rad(1.5)), f_m * std::tan(deg_to_rad(3.0)));
}

// Forward focal paths/s of `base` and of `other` at 10°, 30° and 60° (best of two runs each, all
// threads): by_angle {"10": {BASE_KEY, OTHER_KEY, ratio}}, the two rates over the three angles
// (paths / total time) under the same keys, and their ratio other / base.
nlohmann::json compare_focal_rates(const raytrace::PstProblem& base, const char* base_key,
                                   const raytrace::PstProblem& other, const char* other_key, std::uint64_t paths,
                                   std::uint64_t seed) {
  raytrace::PstOptions opt;
  opt.seed = seed;
  opt.paths_per_angle = paths;
  auto rate = [&](const raytrace::PstProblem& problem, double angle_deg) {
    const std::vector<raytrace::SourceDirection> dir = {{deg_to_rad(angle_deg), 0.0}};
    const double t = best_of(2, [&] { raytrace::compute_pst(problem, dir, raytrace::PstMethod::forward, opt); });
    return static_cast<double>(paths) / t;
  };
  nlohmann::json per_angle = nlohmann::json::object();
  double t_base = 0, t_other = 0;  // seconds per path, summed over the angles
  for (double a : {10.0, 30.0, 60.0}) {
    const double rb = rate(base, a), ro = rate(other, a);
    per_angle[fmt::format("{:g}", a)] = {{base_key, rb}, {other_key, ro}, {"ratio", ro / rb}};
    t_base += 1 / rb;
    t_other += 1 / ro;
  }
  return {{"paths_per_angle", paths},
          {"by_angle", per_angle},
          {base_key, 3 / t_base},
          {other_key, 3 / t_other},
          {"ratio", t_base / t_other}};
}

// Forward focal paths/s through the ideal lens without and with the lumped lens scatter of the
// default scenario (issue 15: the scatter may cost at most 30 %).
nlohmann::json lens_scatter_bench(const raytrace::Scene& baffle_scene, double exit_radius_m, std::uint64_t paths,
                                  std::uint64_t seed) {
  const std::vector<raytrace::MaterialRule> rules = {raytrace::parse_material_rule("*=lambertian:0.04", "stray bench")};
  const std::string model = "roughness:1,6+cl:300";
  const raytrace::Receiver plain = raytrace::Receiver::focal_plane(exit_radius_m, 0.1, field_rectangle(0.1));
  const auto scatter = std::make_shared<const raytrace::LensScatter>(raytrace::LensScatter::parse(model, "stray bench", 550e-9));
  const raytrace::PstProblem ideal = study::pst_problem(baffle_scene, rules, plain);
  const raytrace::PstProblem lumped = study::pst_problem(baffle_scene, rules, plain.with_lens_scatter(scatter));
  nlohmann::json j =
      compare_focal_rates(ideal, "ideal_paths_per_s", lumped, "lens_scatter_paths_per_s", paths, seed);
  j["model"] = model;
  j["slowdown_percent"] = 100 * (1 / j["ratio"].get<double>() - 1);
  return j;
}

// Forward focal paths/s through the ideal lens and through the traced Double Gauss, per angle.
nlohmann::json lens_bench(const geometry::BaffleDesign& design, const raytrace::Scene& baffle_scene,
                          std::uint64_t paths, std::uint64_t seed) {
  const std::vector<raytrace::MaterialRule> rules = {raytrace::parse_material_rule("*=lambertian:0.04", "stray bench")};
  const double r = design.spec.exit_radius_m;
  const raytrace::PstProblem ideal =
      study::pst_problem(baffle_scene, rules, raytrace::Receiver::focal_plane(r, 0.1, field_rectangle(0.1)));
  const std::string file = std::string(STRAY_LENS_DIR) + "/double_gauss_US583336-2.zmx";
  study::LensSetup lens = study::load_lens(file, raytrace::TracedLensOptions{}, r);
  study::fit_lens_to_mask(lens, field_rectangle(lens.lens.efl_m), r);
  const study::TraceProblem through_lens =
      study::trace_problem(design.mesh, rules, study::lens_receiver(lens, r, field_rectangle(lens.lens.efl_m)), &lens);
  nlohmann::json j = compare_focal_rates(ideal, "ideal_paths_per_s", through_lens.problem, "traced_paths_per_s", paths, seed);
  j["lens_file"] = "assets/lenses/double_gauss_US583336-2.zmx";
  j["traced_surfaces"] = lens.lens.surfaces.size() - 1;
  return j;
}

// Forward focal paths/s through the traced Double Gauss without and with scatter on its surfaces.
nlohmann::json surface_scatter_bench(const geometry::BaffleDesign& design, std::uint64_t paths, std::uint64_t seed) {
  const std::vector<raytrace::MaterialRule> rules = {raytrace::parse_material_rule("*=lambertian:0.04", "stray bench")};
  const double r = design.spec.exit_radius_m;
  const std::string file = std::string(STRAY_LENS_DIR) + "/double_gauss_US583336-2.zmx";
  const char* model = "roughness:1+cl:300";
  auto lens_for = [&](const std::string& scatter) {
    raytrace::TracedLensOptions options;
    options.surface_scatter = scatter;
    auto lens = std::make_unique<study::LensSetup>(study::load_lens(file, options, r));
    study::fit_lens_to_mask(*lens, field_rectangle(lens->lens.efl_m), r);
    return lens;
  };
  const auto plain_lens = lens_for("none");
  const auto scattering_lens = lens_for(model);
  const study::TraceProblem plain = study::trace_problem(
      design.mesh, rules, study::lens_receiver(*plain_lens, r, field_rectangle(plain_lens->lens.efl_m)), plain_lens.get());
  const study::TraceProblem scattering = study::trace_problem(
      design.mesh, rules, study::lens_receiver(*scattering_lens, r, field_rectangle(scattering_lens->lens.efl_m)),
      scattering_lens.get());
  nlohmann::json j = compare_focal_rates(plain.problem, "traced_paths_per_s", scattering.problem,
                                         "surface_scatter_paths_per_s", paths, seed);
  j["model"] = model;
  j["slowdown_percent"] = 100 * (1 / j["ratio"].get<double>() - 1);
  return j;
}

// The peak resident memory of a whole-curve adjoint run of `paths` paths × 181 angles on the
// default baffle, in a child process (`/proc/self/exe pst ...`, its output discarded) so that
// nothing the bench itself holds counts: getrusage(RUSAGE_CHILDREN) after it ends.
nlohmann::json memory_run(const geometry::BaffleDesign& design, std::uint64_t paths, const GlobalOptions& global) {
  const std::filesystem::path mesh =
      std::filesystem::temp_directory_path() / fmt::format("stray_bench_{}.obj", static_cast<long>(getpid()));
  geometry::export_mesh(design.mesh, mesh.string(), geometry::LengthUnit::mm);
  std::vector<std::string> args = {"stray", "--seed", std::to_string(global.seed), "--threads",
                                    std::to_string(tbb::this_task_arena::max_concurrency()), "--quiet", "pst",
                                    "--baffle", mesh.string(), "--units", "mm", "--material", "*=lambertian:0.04",
                                    "--angles", "0:90:0.5", "--method", "adjoint", "--rays", std::to_string(paths),
                                    "--json"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const auto t0 = Clock::now();
  const pid_t child = fork();
  if (child == 0) {
    const int null = open("/dev/null", O_WRONLY);
    if (null >= 0) dup2(null, STDOUT_FILENO);
    execv("/proc/self/exe", argv.data());
    _exit(127);
  }
  int status = 0;
  const bool waited = child > 0 && waitpid(child, &status, 0) == child;
  const double seconds = seconds_since(t0);
  std::error_code ignored;
  std::filesystem::remove(mesh, ignored);
  if (!waited || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(fmt::format("stray bench --memory-paths: the child run `stray pst` failed (status {})", status));
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  return {{"paths", paths}, {"angles", 181}, {"method", "adjoint"}, {"seconds", seconds},
          {"peak_rss_mb", static_cast<double>(usage.ru_maxrss) / 1024.0}};
}

void run_bench(const BenchOptions& o, const GlobalOptions& global) {
  const auto bench_start = Clock::now();
  const geometry::BaffleDesign design = geometry::build_baffle(geometry::baffle_spec(geometry::BafflePreset::vaned, {}));
  const raytrace::Scene scene(design.mesh);
  raytrace::PstProblem problem;
  problem.scene = &scene;
  problem.materials = raytrace::assign_materials({raytrace::parse_material_rule("*=lambertian:0.04", "stray bench")},
                                                 scene.part_names());
  problem.receiver = raytrace::Receiver::exit_aperture(design.spec.exit_radius_m);
  auto count = [&](double n) { return static_cast<std::uint64_t>(std::max(1000.0, n * o.scale)); };
  nlohmann::json j;
  j["baffle"] = {{"preset", "vaned"}, {"triangles", design.mesh.triangle_count()}, {"materials", "*=lambertian:0.04"},
                 {"receiver", "exit"}};
  j["threads"] = tbb::this_task_arena::max_concurrency();
  j["seed"] = global.seed;

  // Ray throughput: raw Embree vs the engine's API, one thread, same rays.
  log_info("bench: ray throughput (1 thread)");
  const auto rays = engine_like_rays(scene, design.spec.exit_radius_m, count(150'000), global.seed);
  raytrace::RawRayBatch raw(rays);
  double t_raw = 0, t_engine = 0;
  std::size_t hits_raw = 0, hits_engine = 0;
  tbb::task_arena one(1);
  one.execute([&] {
    t_raw = best_of(3, [&] { hits_raw = scene.raw_intersect_all(raw); });
    t_engine = best_of(3, [&] {
      hits_engine = 0;
      for (const auto& r : rays) hits_engine += scene.intersect(r).valid();
    });
  });
  if (hits_raw != hits_engine)
    log_warn("bench: raw Embree hit {} rays, the engine {}: float vs double rays differ at grazing edges", hits_raw,
             hits_engine);
  const double embree_rps = static_cast<double>(rays.size()) / t_raw;
  const double engine_rps = static_cast<double>(rays.size()) / t_engine;
  j["rays"] = rays.size();
  j["embree_rays_per_s"] = embree_rps;
  j["engine_rays_per_s"] = engine_rps;
  j["ratio"] = engine_rps / embree_rps;

  // Figures of merit per method and angle.
  log_info("bench: figures of merit at 20, 30, 45, 60 deg");
  const std::vector<double> fom_angles = {20, 30, 45, 60};
  nlohmann::json fom_json, err_json;
  for (const auto method : {raytrace::PstMethod::forward_analog, raytrace::PstMethod::forward}) {
    const std::string name = raytrace::method_name(method);
    raytrace::PstOptions opt;
    opt.seed = global.seed;
    opt.paths_per_angle = count(200'000);
    for (double a : fom_angles) {
      const std::vector<raytrace::SourceDirection> dir = {{deg_to_rad(a), 0.0}};
      // The same run three times, its shortest time: a run of a tenth of a second varies by a
      // fifth from one run to the next, and the shortest favours the forward method.
      raytrace::PstCurve c;
      const double t = best_of(3, [&] { c = raytrace::compute_pst(problem, dir, method, opt); });
      fom_json[name][fmt::format("{:g}", a)] = fom(c.points[0], t);
      err_json[name][fmt::format("{:g}", a)] = {{"pst", c.points[0].pst.mean}, {"rel_err", c.points[0].pst.rel_error()},
                                                {"seconds", t}, {"paths", opt.paths_per_angle}};
    }
  }
  for (const auto method : {raytrace::PstMethod::adjoint, raytrace::PstMethod::adjoint_binned}) {
    const std::string name = raytrace::method_name(method);
    std::vector<raytrace::SourceDirection> dirs;
    for (double a : fom_angles) dirs.push_back({deg_to_rad(a), 0.0});
    raytrace::PstOptions opt;
    opt.seed = global.seed;
    opt.paths_per_angle = count(200'000);
    const auto t0 = Clock::now();
    const raytrace::PstCurve c = raytrace::compute_pst(problem, dirs, method, opt);
    const double t = seconds_since(t0);
    for (std::size_t i = 0; i < dirs.size(); ++i) {
      const std::string key = fmt::format("{:g}", fom_angles[i]);
      fom_json[name][key] = fom(c.points[i], t);
      err_json[name][key] = {{"pst", c.points[i].pst.mean}, {"rel_err", c.points[i].pst.rel_error()},
                             {"seconds", t}, {"paths", opt.paths_per_angle}};
    }
  }
  j["fom"] = fom_json;
  j["fom_runs"] = err_json;

  // Thread scaling of the forward estimator.
  log_info("bench: thread speed-up (forward, 30 deg)");
  {
    raytrace::PstOptions opt;
    opt.seed = global.seed;
    opt.paths_per_angle = count(200'000);
    const std::vector<raytrace::SourceDirection> dir = {{deg_to_rad(30.0), 0.0}};
    auto timed = [&](int threads) {
      tbb::task_arena arena(threads);
      double t = 0;
      arena.execute([&] { t = best_of(2, [&] { raytrace::compute_pst(problem, dir, raytrace::PstMethod::forward, opt); }); });
      return t;
    };
    const double t1 = timed(1), t2 = timed(2);
    j["thread_speedup"] = t1 / t2;
    j["thread_seconds"] = {{"1", t1}, {"2", t2}};
  }

  // The whole default curve to the target error, adjoint.
  log_info("bench: full curve 0:90:0.5 to {:g} % where PST >= {:g} (adjoint)", 100 * o.target_rel_err, o.pst_floor);
  {
    std::vector<raytrace::SourceDirection> dirs;
    for (int k = 0; k <= 180; ++k) dirs.push_back({deg_to_rad(0.5 * k), 0.0});
    auto worst = [&](const raytrace::PstCurve& c) {
      double w = 0;
      for (const auto& p : c.points)
        if (p.pst.mean >= o.pst_floor) w = std::max(w, p.pst.rel_error());
      return w;
    };
    raytrace::PstOptions opt;
    opt.seed = global.seed;
    opt.paths_per_angle = count(20'000);
    const auto t0 = Clock::now();
    raytrace::PstCurve c = raytrace::estimate_adjoint(problem, dirs, opt);
    const std::uint64_t pilot_paths = opt.paths_per_angle;
    // Size the next run from the worst error seen (error ∝ 1/√paths), with 20 % to spare; every
    // run's time counts.
    for (int run = 0; run < 4 && worst(c) > o.target_rel_err; ++run) {
      const double ratio = worst(c) / o.target_rel_err;
      opt.paths_per_angle = static_cast<std::uint64_t>(std::ceil(static_cast<double>(opt.paths_per_angle) * 1.2 * ratio * ratio));
      c = raytrace::estimate_adjoint(problem, dirs, opt);
    }
    const double t = seconds_since(t0);
    // Whole-curve figures of merit: the adjoint's from this run (its time buys all 181 angles);
    // the forward methods' from their single-angle runs above, whose cost per curve is the
    // number of angles times the single-angle time at the same error.
    nlohmann::json curve_fom;
    for (std::size_t i = 0; i < fom_angles.size(); ++i) {
      const std::string key = fmt::format("{:g}", fom_angles[i]);
      const auto k = static_cast<std::size_t>(std::lround(fom_angles[i] / 0.5));
      curve_fom["adjoint"][key] = fom(c.points[k], t);
      for (const char* m : {"forward", "forward-analog"})
        curve_fom[m][key] = fom_json[m][key].get<double>() / static_cast<double>(dirs.size());
      const double fwd = curve_fom["forward"][key].get<double>();
      curve_fom["adjoint_over_forward"][key] = fwd > 0 ? curve_fom["adjoint"][key].get<double>() / fwd : 0.0;
    }
    j["fom_full_curve"] = curve_fom;
    std::size_t above = 0;
    for (const auto& p : c.points) above += p.pst.mean >= o.pst_floor;
    j["full_curve_seconds"] = t;
    j["full_curve"] = {{"method", c.method}, {"angles", dirs.size()}, {"points_above_floor", above}, {"pilot_paths", pilot_paths},
                       {"paths", opt.paths_per_angle}, {"worst_rel_err", worst(c)},
                       {"target_rel_err", o.target_rel_err}, {"pst_floor", o.pst_floor},
                       {"min_pst_above_floor", [&] {
                          double m = 1e300;
                          for (const auto& p : c.points)
                            if (p.pst.mean >= o.pst_floor) m = std::min(m, p.pst.mean);
                          return above ? m : 0.0;
                        }()}};
  }
  log_info("bench: forward focal paths/s, ideal lens vs the traced 6-element Double Gauss");
  j["lens"] = lens_bench(design, scene, count(200'000), global.seed);
  log_info("bench: forward focal paths/s, traced lens without and with surface scatter");
  j["surface_scatter"] = surface_scatter_bench(design, count(100'000), global.seed);
  log_info("bench: forward focal paths/s, ideal lens without and with its lumped lens scatter");
  j["lens_scatter"] = lens_scatter_bench(scene, design.spec.exit_radius_m, count(400'000), global.seed);
  if (o.memory_paths > 0) {
    log_info("bench: peak memory of a {}-path, 181-angle adjoint run (child process)", o.memory_paths);
    j["memory_run"] = memory_run(design, o.memory_paths, global);
  }
  j["seconds"] = seconds_since(bench_start);
  // Peak resident memory of this process (getrusage, kB on Linux), and issue 16's goals.
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  j["peak_rss_mb"] = static_cast<double>(usage.ru_maxrss) / 1024.0;
  {
    double worst_ratio = 1e300;
    for (double a : {30.0, 45.0, 60.0})
      worst_ratio = std::min(worst_ratio, j["fom_full_curve"]["adjoint_over_forward"][fmt::format("{:g}", a)].get<double>());
    const double curve_s = j["full_curve_seconds"].get<double>(), rss = j["peak_rss_mb"].get<double>();
    j["goals"] = {
        {"fom_adjoint_over_forward_30_60", {{"measured", worst_ratio}, {"goal_at_least", 10.0}, {"met", worst_ratio >= 10.0}}},
        {"full_curve_seconds", {{"measured", curve_s}, {"goal_at_most", 15.0}, {"met", curve_s <= 15.0}}},
        {"peak_rss_mb", {{"measured", rss}, {"goal_at_most", 200.0}, {"met", rss <= 200.0}}}};
    if (j.contains("memory_run")) {
      const double m = j["memory_run"]["peak_rss_mb"].get<double>();
      j["goals"]["memory_run_peak_rss_mb"] = {{"measured", m}, {"goal_at_most", 200.0}, {"met", m <= 200.0}};
    }
  }

  if (o.json) {
    fmt::print("{}\n", j.dump(2));
    return;
  }
  fmt::print("stray bench on the default baffle ({} triangles), {} threads, seed {}\n", design.mesh.triangle_count(),
             j["threads"].get<int>(), global.seed);
  fmt::print("  raw Embree rtcIntersect1  {:12.4g} rays/s (1 thread, {} rays)\n", embree_rps, rays.size());
  fmt::print("  engine Scene::intersect   {:12.4g} rays/s   ratio {:.3f}\n", engine_rps, engine_rps / embree_rps);
  fmt::print("  figure of merit 1/(rel_err^2 s):\n    {:<15}", "angle [deg]");
  for (double a : fom_angles) fmt::print("{:>12g}", a);
  fmt::print("\n");
  for (const char* m : {"forward-analog", "forward", "adjoint", "adjoint-binned"}) {
    fmt::print("    {:<15}", m);
    for (double a : fom_angles) fmt::print("{:12.4g}", fom_json[m][fmt::format("{:g}", a)].get<double>());
    fmt::print("\n");
  }
  fmt::print("  whole-curve figure of merit (181 angles):\n");
  for (const char* m : {"forward-analog", "forward", "adjoint", "adjoint_over_forward"}) {
    fmt::print("    {:<15}", m);
    for (double a : fom_angles) fmt::print("{:12.4g}", j["fom_full_curve"][m][fmt::format("{:g}", a)].get<double>());
    fmt::print("\n");
  }
  fmt::print("  thread speed-up (2 vs 1)  {:.3f}\n", j["thread_speedup"].get<double>());
  fmt::print("  full curve 0:90:0.5       {:.2f} s (worst rel. error {:.4f} over {} points with PST >= {:g})\n",
             j["full_curve_seconds"].get<double>(), j["full_curve"]["worst_rel_err"].get<double>(),
             j["full_curve"]["points_above_floor"].get<std::size_t>(), o.pst_floor);
  // A focal paths/s comparison block (compare_focal_rates): per angle, then over the three.
  auto rates = [](const nlohmann::json& block, const std::string& title, const char* base, const char* other) {
    fmt::print("  focal forward paths/s: {}\n", title);
    for (const auto& [angle, v] : block["by_angle"].items())
      fmt::print("    {:>4}°  {:12.4g}  {:12.4g}  ratio {:.3f}\n", angle, v[base].get<double>(), v[other].get<double>(),
                 v["ratio"].get<double>());
    fmt::print("    all    {:12.4g}  {:12.4g}  ratio {:.3f}{}\n", block[base].get<double>(), block[other].get<double>(),
               block["ratio"].get<double>(),
               block.contains("slowdown_percent")
                   ? fmt::format(" (slowdown {:.1f} %)", block["slowdown_percent"].get<double>())
                   : "");
  };
  rates(j["lens"], fmt::format("ideal lens vs the traced Double Gauss ({} surfaces)", j["lens"]["traced_surfaces"].get<std::size_t>()),
        "ideal_paths_per_s", "traced_paths_per_s");
  rates(j["lens_scatter"], "ideal lens without vs with lens scatter " + j["lens_scatter"]["model"].get<std::string>(),
        "ideal_paths_per_s", "lens_scatter_paths_per_s");
  rates(j["surface_scatter"], "traced lens without vs with surface scatter " + j["surface_scatter"]["model"].get<std::string>(),
        "traced_paths_per_s", "surface_scatter_paths_per_s");
  fmt::print("  goals (issue 16):\n");
  for (const auto& [name, g] : j["goals"].items())
    fmt::print("    {:<32} {:10.4g}  {} {:g}: {}\n", name, g["measured"].get<double>(),
               g.contains("goal_at_least") ? ">=" : "<=",
               g.contains("goal_at_least") ? g["goal_at_least"].get<double>() : g["goal_at_most"].get<double>(),
               g["met"].get<bool>() ? "met" : "missed");
}

void add_bench_command(CLI::App& parent, const GlobalOptions& global) {
  auto* cmd = parent.add_subcommand("bench", "Measure ray throughput, figures of merit, thread scaling and the time "
                                             "of a full PST curve on the default baffle");
  auto o = std::make_shared<BenchOptions>();
  cmd->add_flag("--json", o->json, "Print one JSON object on stdout");
  cmd->add_option("--scale", o->scale, "Multiply every ray and path count (longer, steadier figures)")
      ->check(CLI::Range(0.01, 100.0))
      ->capture_default_str();
  cmd->add_option("--target-rel-err", o->target_rel_err, "Relative error target of the full curve")
      ->check(CLI::Range(1e-4, 1.0))
      ->capture_default_str();
  cmd->add_option("--pst-floor", o->pst_floor, "PST below which the full-curve target does not apply")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--memory-paths", o->memory_paths,
                  "Also run `stray pst --method adjoint --angles 0:90:0.5 --rays N` on the default baffle in a child "
                  "process and report its peak resident memory (memory_run, goal <= 200 MB); 1e8 takes about 4 min on "
                  "2 cores (default 0: not run)")
      ->check(CLI::Range(std::uint64_t{0}, std::uint64_t{10'000'000'000}));
  cmd->callback([o, &global] { run_bench(*o, global); });
}

const CommandRegistration reg{"bench", 90, &add_bench_command};

}  // namespace
}  // namespace stray::app
