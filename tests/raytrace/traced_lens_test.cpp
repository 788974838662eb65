// The traced lens (raytrace/optical_surface.h, dielectric_interface.h, traced_lens.h, lens_path.cpp)
// against closed forms and the reference real-ray trace (docs/model.md §5):
//  - Fresnel at normal incidence R = ((n−1)/(n+1))²; Snell's law n1 sin θ1 = n2 sin θ2; total
//    internal reflection beyond the critical angle; the roulette picks reflection with frequency R.
//  - A plane-parallel N-BK7 plate in a collimated beam at normal incidence, detector behind it: the
//    total transmission summed over all incoherent bounces is (1−R)/(1+R) = 2n/(n²+1); the direct
//    (no reflection) part T² = (1−R)²; the ghosts (2, 4, … reflections) T²R²/(1−R²), whose leading
//    term is the two-reflection ghost T²R². Within 3σ; the energy ledger balances to 1e-9.
//  - Ghost splitting (PstOptions::max_ghost_order = K, raytrace/lens_path.cpp) on the same plate with
//    a beam narrower than the plate and the mask (score scale s = beam area/mask area), traced as
//    estimate_forward traces its paths: the direct part is s·T² on every path. A branch that has
//    taken fewer than K reflections splits at every surface, so the
//    ghosts with 2j ≤ K − 1 reflections are exact: G_K = T²·Σ_{j=1}^{⌊(K−1)/2⌋} R^{2j}. The branch
//    that takes the K-th reflection carries T·R^K and goes on by roulette: each of its arrivals
//    scores s·T·R^K, so every path's ghost score is s·G_K + m·s·T·R^K with m whole (to 1e-6), and
//    E[m]·T·R^K is the remainder T²·Σ_{j>⌊(K−1)/2⌋} R^{2j} (within 3σ of the m's). For K = 12 the
//    remainder is below 1e-13 of the ghost: ghost = s·T²R²/(1−R²) and PST = s·(1−R)/(1+R), both
//    to 1e-9 with 2048 paths. K = 0 is the roulette.
//  - An uncoated singlet at 1° off axis (no mechanics: all ghost light is direct light): the ghost
//    share's relative 1σ error (from per-path ghost scores) is ≥ 5× smaller with K = 2 than with
//    K = 0 at the same path count, the two means agreeing within 3σ, and the PSTs too.
//  - Rays traced through the Embree scene of a singlet and of a cemented doublet land where the
//    reference real-ray trace (optics/real_ray.h) puts them, to 1 nm (so the spot RMS agrees far
//    better than the 1 % the exact surfaces must meet), on axis and off axis.
//  - A star at 1° lands at the traced chief-ray image point and at EFL·tan θ within the lens's own
//    distortion.
//  - Forward (NEE + MIS) and adjoint agree within 3σ on the focal PST of a Lambertian tube in front
//    of an uncoated singlet with its barrel (ghosts and lens-part scatter present, no direct light);
//    by_mechanism sums to the PST; the result is bit-identical for 1 and 2 threads (forward and
//    adjoint, with ghost splitting K = 0, 2, 4 and direct light on the lens).
#include "raytrace/traced_lens.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>
#include <oneapi/tbb/task_arena.h>

#include "core/error.h"
#include "core/units.h"
#include "optics/glass_catalog.h"
#include "optics/lens_metrics.h"
#include "optics/paraxial.h"
#include "optics/real_ray.h"
#include "raytrace/adjoint_estimator.h"
#include "raytrace/collimated_source.h"
#include "raytrace/dielectric_interface.h"
#include "raytrace/focal_map.h"
#include "raytrace/forward_estimator.h"
#include "raytrace/forward_path.h"
#include "raytrace/material_map.h"
#include "raytrace/lens_test_problem.h"
#include "raytrace/test_meshes.h"

namespace stray::raytrace {
namespace {

constexpr double kWavelength = 550e-9;

optics::Material glass(const char* name) { return optics::material_from_name(name, optics::GlassCatalog::standard()); }

optics::Surface surface(double radius_m, double thickness_m, optics::Material material, double sd_m) {
  optics::Surface s;
  s.curvature_per_m = std::isinf(radius_m) ? 0.0 : 1.0 / radius_m;
  s.thickness_m = thickness_m;
  s.material = std::move(material);
  s.semi_diameter_m = sd_m;
  return s;
}

// Plano-convex N-BK7 singlet (Thorlabs LA1131-like: R = 51.68 mm, 4 mm), EFL ≈ 100 mm.
optics::Prescription singlet() {
  optics::Prescription p;
  p.name = "singlet";
  p.surfaces.push_back(surface(0.05168, 0.004, glass("N-BK7"), 0.0127));
  p.surfaces.push_back(surface(INFINITY, 0.0962, optics::Material::air(), 0.0127));
  return p;
}

// A cemented achromat (AC254-100-A-like: N-BK7 / SF5).
optics::Prescription doublet() {
  optics::Prescription p;
  p.name = "doublet";
  p.surfaces.push_back(surface(0.06275, 0.004, glass("N-BK7"), 0.0127));
  p.surfaces.push_back(surface(-0.04571, 0.0025, glass("SF5"), 0.0127));
  p.surfaces.push_back(surface(-0.18888, 0.0971, optics::Material::air(), 0.0127));
  return p;
}

TEST(DielectricInterface, FresnelSnellAndTotalInternalReflection) {
  const double n = optics::GlassCatalog::standard().index("N-BK7", kWavelength);
  const double r0 = std::pow((n - 1) / (n + 1), 2);
  EXPECT_NEAR(fresnel_reflectance(1.0, 1.0, n), r0, 1e-15);
  EXPECT_NEAR(fresnel_reflectance(1.0, n, 1.0), r0, 1e-15);
  EXPECT_NEAR(r0, 0.0424, 5e-4);  // docs/model.md §5: N-BK7 at 0.55 µm
  // Snell at 40° from air into glass.
  const double th = deg_to_rad(40.0);
  const Eigen::Vector3d d(std::sin(th), 0.0, -std::cos(th));
  Eigen::Vector3d t;
  ASSERT_TRUE(refract(d, Eigen::Vector3d::UnitZ(), 1.0 / n, t));
  EXPECT_NEAR(n * std::hypot(t.x(), t.y()), std::sin(th), 1e-14);
  EXPECT_NEAR(t.norm(), 1.0, 1e-14);
  // From glass at 45° > critical angle asin(1/n) ≈ 41.2°: no refraction, R = 1.
  const Eigen::Vector3d g(std::sin(deg_to_rad(45.0)), 0.0, -std::cos(deg_to_rad(45.0)));
  EXPECT_FALSE(refract(g, Eigen::Vector3d::UnitZ(), n, t));
  EXPECT_EQ(fresnel_reflectance(std::cos(deg_to_rad(45.0)), n, 1.0), 1.0);
  // The roulette reflects with frequency R (binomial 3σ).
  const int draws = 400'000;
  int reflected = 0;
  for (int i = 0; i < draws; ++i) {
    Rng rng(7, 1, static_cast<std::uint64_t>(i));
    reflected += sample_interface(Eigen::Vector3d(0, 0, -1), Eigen::Vector3d::UnitZ(), 1.0, n, -1.0, rng).reflected;
  }
  const double sigma = std::sqrt(r0 * (1 - r0) / draws);
  EXPECT_NEAR(static_cast<double>(reflected) / draws, r0, 3 * sigma);
}

// A 5 mm plate of index n (radius 20 mm, front 1 mm below the exit plane), a non-reflecting
// detector 50 mm below.
std::vector<OpticalSurface> plate_surfaces(double n) {
  std::vector<OpticalSurface> s(3);
  for (auto& x : s) x.radius_m = 0.02;
  s[0].name = "plate_front", s[0].vertex_z_m = -0.001, s[0].index_above = 1.0, s[0].index_below = n;
  s[1].name = "plate_back", s[1].vertex_z_m = -0.006, s[1].index_above = n, s[1].index_below = 1.0;
  s[2].name = "detector", s[2].kind = OpticalSurface::Kind::detector, s[2].vertex_z_m = -0.05, s[2].reflectance = 0.0;
  return s;
}

TEST(TracedLens, PlaneParallelPlateTransmissionAndGhosts) {
  const double n = optics::GlassCatalog::standard().index("N-BK7", kWavelength);
  const double R = std::pow((n - 1) / (n + 1), 2), T = 1 - R;
  const Scene scene(geometry::Mesh{}, plate_surfaces(n));
  const Receiver receiver = Receiver::traced_lens(0.012, 0.1, geometry::FocalMask::rectangle(0.012, 0.012),
                                                  Receiver::LensGeometry{-0.001, -0.05, 0.0});
  const PstProblem problem = test::lens_problem(scene, receiver, "absorber", scene.part_count());
  PstOptions options;
  options.paths_per_angle = 400'000;
  const PstCurve c = compute_pst(problem, std::vector<SourceDirection>{{0.0, 0.0}}, PstMethod::forward, options);
  const PstPoint& p = c.points[0];
  // Every path that reaches the mask scores 1 × disk area/mask area with the disk's fraction
  // landing in the mask: PST = T_total exactly in expectation.
  EXPECT_NEAR(p.pst.mean, (1 - R) / (1 + R), 3 * p.pst.std_error);
  EXPECT_NEAR((1 - R) / (1 + R), 2 * n / (n * n + 1), 1e-15);
  const auto& m = p.by_mechanism;
  const double ghost = T * T * R * R / (1 - R * R);
  // Bernoulli-like per-path scores: σ of a share ≈ √(share·scale/N) with the disk/mask scale.
  const double scale = p.pst.mean > 0 ? (p.pst.std_error * p.pst.std_error * p.paths) / p.pst.mean + p.pst.mean : 1.0;
  EXPECT_NEAR(m[static_cast<int>(Mechanism::direct)], T * T, 3 * std::sqrt(T * T * scale / p.paths));
  EXPECT_NEAR(m[static_cast<int>(Mechanism::ghost)], ghost, 3 * std::sqrt(ghost * scale / p.paths));
  EXPECT_GT(m[static_cast<int>(Mechanism::ghost)], 0.0);
  EXPECT_EQ(m[static_cast<int>(Mechanism::baffle)], 0.0);
  EXPECT_NEAR(m[0] + m[1] + m[2] + m[3], p.pst.mean, 1e-12 * p.pst.mean);
  EXPECT_LT(std::abs(p.energy.imbalance()), 1e-9 * p.energy.injected);
}

TEST(TracedLens, PlateGhostsBySplittingHaveTheirClosedForm) {
  const double n = optics::GlassCatalog::standard().index("N-BK7", kWavelength);
  const double R = std::pow((n - 1) / (n + 1), 2), T = 1 - R;
  const Scene scene(geometry::Mesh{}, plate_surfaces(n));
  const Receiver receiver =
      Receiver::traced_lens(0.012, 0.1, geometry::FocalMask::disk(0.0125), Receiver::LensGeometry{-0.001, -0.05, 0.0});
  const PstProblem problem = test::lens_problem(scene, receiver, "absorber", scene.part_count());
  // A beam of 12 mm radius (compute_pst's disk would cover the plate's bounding box, partly outside
  // it and the mask): every path lands inside the mask and scores the same but for the
  // roulette-sampled remainder.
  const CollimatedSource beam(Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0.0, 0.0, 0.01), 0.012);
  const double scale = beam.disk_area_m2() / receiver.averaging_area_m2();
  const double full_ghost = T * T * R * R / (1 - R * R);
  PstOptions options;
  const std::uint64_t paths = 2048;
  for (int k : {1, 2, 3, 4, 5, 12}) {
    options.max_ghost_order = k;
    double exact = 0.0;  // G_K
    for (int j = 1; 2 * j <= k - 1; ++j) exact += T * T * std::pow(R, 2 * j);
    const double quantum = scale * T * std::pow(R, k);
    // Path by path: direct s·T², ghost s·G_K + m·quantum with m whole.
    Tally total(options.max_order, scene.part_count());
    double m_sum = 0.0, m_sum_sq = 0.0, worst_direct = 0.0, worst_whole = 0.0;
    for (std::uint64_t i = 0; i < paths; ++i) {
      Tally tally(options.max_order, scene.part_count());
      trace_forward_paths(problem, beam, 0, i, i + 1, options, tally, nullptr);
      const auto& m = tally.by_mechanism;
      worst_direct = std::max(worst_direct, std::abs(m[static_cast<int>(Mechanism::direct)] / (scale * T * T) - 1));
      const double arrivals = (m[static_cast<int>(Mechanism::ghost)] - scale * exact) / quantum;
      worst_whole = std::max(worst_whole, std::abs(arrivals - std::round(arrivals)));
      EXPECT_GT(arrivals, -1e-6) << "K " << k;
      m_sum += std::round(arrivals);
      m_sum_sq += std::round(arrivals) * std::round(arrivals);
      total.merge(tally);
    }
    EXPECT_LT(worst_direct, 1e-12) << "K " << k;
    const PstPoint p = finalize(total, 0.0, 0.0, scene.part_names());
    const double ghost = p.by_mechanism[static_cast<int>(Mechanism::ghost)];
    if (k < 12) {
      EXPECT_LT(worst_whole, 1e-6) << "K " << k;
      const Estimate m = estimate_from_sums(m_sum, m_sum_sq, paths);
      EXPECT_NEAR(m.mean, (full_ghost - exact) / (T * std::pow(R, k)), 3 * m.std_error) << "K " << k;
      EXPECT_GT(m.mean, 0.0) << "K " << k;
    } else {
      EXPECT_NEAR(ghost, scale * full_ghost, 1e-9 * ghost);
      EXPECT_NEAR(p.pst.mean, scale * (1 - R) / (1 + R), 1e-9 * p.pst.mean);
    }
    EXPECT_EQ(p.by_mechanism[static_cast<int>(Mechanism::baffle)], 0.0);
    EXPECT_LT(std::abs(p.energy.imbalance()), 1e-9 * p.energy.injected) << "K " << k;
  }
  // E.g. K = 2 (the default): T² exact, the two-reflection ghost's last transmission a roulette
  // (quantum T·R²); K = 4: T²R² exact; K = 5: T²R² + T²R⁴ exact, the ≥ 6-reflection ghosts sampled.
}

// Per-path scores of one mechanism: mean and 1σ error of the mean over `paths` paths traced as
// estimate_forward does (stream 0: the first direction).
Estimate mechanism_share(const PstProblem& problem, const SourceDirection& dir, const PstOptions& options,
                         Mechanism mechanism, std::uint64_t paths) {
  const CollimatedSource source(dir, problem.scene->vertices_m(), problem.receiver.aperture_radius_m());
  EnergyLedger energy;
  double sum = 0.0, sum_sq = 0.0;
  for (std::uint64_t i = 0; i < paths; ++i) {
    Tally tally(options.max_order, problem.scene->part_count());
    trace_forward_paths(problem, source, 0, i, i + 1, options, tally, nullptr);
    const double x = tally.by_mechanism[static_cast<int>(mechanism)];
    sum += x;
    sum_sq += x * x;
    energy.merge(tally.energy);
  }
  EXPECT_LT(std::abs(energy.imbalance()), 1e-9 * energy.injected);
  return estimate_from_sums(sum, sum_sq, paths);
}

TEST(TracedLens, GhostSplittingCutsTheGhostErrorThroughASinglet) {
  TracedLensOptions o;  // file image plane, 3 % detector reflectance, uncoated
  o.mechanics = false;
  const TracedLens traced = place_lens(singlet(), o, 0.012);
  const Scene scene(geometry::Mesh{}, traced.surfaces);
  const double f = traced.efl_m;
  const Receiver receiver = Receiver::traced_lens(
      0.012, f, geometry::FocalMask::rectangle(f * std::tan(deg_to_rad(3.0)), f * std::tan(deg_to_rad(3.0))), traced.geometry);
  const PstProblem problem = test::lens_problem(scene, receiver, "absorber", scene.part_count());
  const SourceDirection dir{deg_to_rad(1.0), 0.0};
  PstOptions options;
  const std::uint64_t paths = 400'000;
  options.max_ghost_order = 0;
  const Estimate roulette = mechanism_share(problem, dir, options, Mechanism::ghost, paths);
  options.max_ghost_order = 2;
  const Estimate split = mechanism_share(problem, dir, options, Mechanism::ghost, paths);
  if (std::getenv("STRAY_DEBUG_LENS"))
    std::printf("ghost share at 1 deg, %llu paths: roulette %.5g +- %.3g (%.3g), split %.5g +- %.3g (%.3g)\n",
                static_cast<unsigned long long>(paths), roulette.mean, roulette.std_error, roulette.rel_error(),
                split.mean, split.std_error, split.rel_error());
  ASSERT_GT(roulette.mean, 0.0);
  ASSERT_GT(split.mean, 0.0);
  EXPECT_GE(roulette.rel_error(), 5 * split.rel_error());
  EXPECT_NEAR(roulette.mean, split.mean, 3 * std::hypot(roulette.std_error, split.std_error));
  // The PST as compute_pst gives it.
  options.paths_per_angle = paths;
  options.max_ghost_order = 0;
  const PstPoint a = compute_pst(problem, std::vector<SourceDirection>{dir}, PstMethod::forward, options).points[0];
  options.max_ghost_order = 2;
  const PstPoint b = compute_pst(problem, std::vector<SourceDirection>{dir}, PstMethod::forward, options).points[0];
  EXPECT_NEAR(a.pst.mean, b.pst.mean, 3 * std::hypot(a.pst.std_error, b.pst.std_error));
  EXPECT_NEAR(b.by_mechanism[static_cast<int>(Mechanism::ghost)], split.mean, 1e-12 * split.mean);
  EXPECT_LT(std::abs(b.energy.imbalance()), 1e-9 * b.energy.injected);
}

// Our scene's landing point of a collimated ray (lens frame: direction (0, sin θ, cos θ) through
// (x, y) at the first vertex plane) against the reference real-ray trace.
void expect_rays_match_reference(const optics::Prescription& lens) {
  TracedLensOptions o;
  o.image_plane = ImagePlane::paraxial;
  o.mechanics = false;
  TracedLens traced = place_lens(lens, o, 0.0127);
  for (auto& s : traced.surfaces)
    if (s.kind == OpticalSurface::Kind::interface) s.reflectance = 0.0;  // transmit every ray
  const Scene scene(geometry::Mesh{}, traced.surfaces);
  const Receiver receiver = Receiver::traced_lens(0.0127, traced.efl_m, geometry::FocalMask::disk(0.02), traced.geometry);
  const PstProblem problem = test::lens_problem(scene, receiver, "absorber", scene.part_count());
  const optics::ParaxialResult para = optics::analyse_paraxial(lens, kWavelength);
  double worst = 0.0;
  int arrived = 0;
  for (double field_deg : {0.0, 1.0, 2.5}) {
    const double th = deg_to_rad(field_deg);
    for (int i = -6; i <= 6; ++i)
      for (int j = -6; j <= 6; ++j) {
        const double x = 0.0018 * i, y = 0.0018 * j;
        if (std::hypot(x, y) > 0.011) continue;
        const Eigen::Vector3d dir_lens(0.0, std::sin(th), std::cos(th));
        const Eigen::Vector3d origin_lens(x, y - 0.002 * std::tan(th), -0.002);
        const optics::RealRayResult ref =
            optics::trace_real_ray(lens, kWavelength, origin_lens, dir_lens, para.paraxial_image_z_m);
        if (ref.fate != optics::RayFate::arrived) continue;
        Ray ray{Eigen::Vector3d(origin_lens.x(), origin_lens.y(), traced.first_vertex_z_m - origin_lens.z()),
                Eigen::Vector3d(dir_lens.x(), dir_lens.y(), -dir_lens.z())};
        Rng rng(1, 2, 3);
        bool reflected = false;
        const ChainEnd end = follow_optics(problem, ray, rng, reflected);
        ASSERT_EQ(end.kind, ChainEnd::Kind::detector);
        EXPECT_FALSE(reflected);
        worst = std::max(worst, std::hypot(end.point.x() - ref.position_m.x(), end.point.y() - ref.position_m.y()));
        ++arrived;
      }
  }
  EXPECT_GT(arrived, 300);
  EXPECT_LT(worst, 1e-9) << lens.name;
}

TEST(TracedLens, RaysLandWhereTheReferenceTracePutsThem) {
  expect_rays_match_reference(singlet());
  expect_rays_match_reference(doublet());
}

TEST(TracedLens, OffAxisStarLandsAtTheChiefRayPoint) {
  const optics::Prescription lens = doublet();
  TracedLensOptions o;
  o.image_plane = ImagePlane::paraxial;
  o.mechanics = false;
  const TracedLens traced = place_lens(lens, o, 0.0127);
  const Scene scene(geometry::Mesh{}, traced.surfaces);
  const Receiver receiver = Receiver::traced_lens(0.0127, traced.efl_m, geometry::FocalMask::disk(0.01), traced.geometry);
  const PstProblem problem = test::lens_problem(scene, receiver, "absorber", scene.part_count());
  const double theta = deg_to_rad(1.0);
  FocalMapSpec spec;
  spec.cols = spec.rows = 200;
  spec.width_m = spec.height_m = 0.006;  // 30 µm pixels around the axis
  PstOptions options;
  options.paths_per_angle = 100'000;
  // ψ = 90°: the light travels towards −y, landing at y = −h.
  const FocalMapResult map = estimate_focal_map(problem, {theta, kPi / 2}, options, spec);
  // Centroid in a 7×7-pixel window about the brightest pixel (the star's spot, not its ghosts).
  int best = 0;
  for (int i = 1; i < spec.rows * spec.cols; ++i)
    if (map.irradiance_w_m2[i] > map.irradiance_w_m2[best]) best = i;
  const int br = best / spec.cols, bc = best % spec.cols;
  double sw = 0, sx = 0, sy = 0;
  const double px = spec.width_m / spec.cols;
  for (int r = br - 3; r <= br + 3; ++r)
    for (int cc = bc - 3; cc <= bc + 3; ++cc) {
      const double e = map.at(r, cc);
      sw += e;
      sx += e * (-spec.width_m / 2 + (cc + 0.5) * px);
      sy += e * (spec.height_m / 2 - (r + 0.5) * px);
    }
  const double x = sx / sw, y = sy / sw;
  const optics::FieldPoint chief = optics::field_point(lens, kWavelength, theta);
  EXPECT_NEAR(x, 0.0, 0.3 * px);
  EXPECT_NEAR(y, -chief.chief_ray_height_m, 0.3 * px);
  const double paraxial = traced.efl_m * std::tan(theta);
  EXPECT_NEAR(-y, paraxial, std::abs(chief.distortion) * paraxial + 0.3 * px);
}

TEST(TracedLens, ForwardAndAdjointAgreeThroughAnUncoatedSingletWithItsBarrel) {
  TracedLensOptions o;  // file image plane, 3 % detector reflectance, generated barrel and edges
  const TracedLens traced = place_lens(singlet(), o, 0.012);
  geometry::Mesh mesh = test::mesh_of({test::tube_part("tube", 0.012, 0.0, 0.1, 128)});
  const std::size_t first_lens_part = mesh.parts.size();
  for (const auto& part : traced.mechanics.parts) mesh.parts.push_back(part);
  ASSERT_FALSE(traced.mechanics.parts.empty());
  const Scene scene(mesh, traced.surfaces);
  const double f = traced.efl_m;
  const Receiver receiver = Receiver::traced_lens(
      0.012, f, geometry::FocalMask::rectangle(f * std::tan(deg_to_rad(1.5)), f * std::tan(deg_to_rad(3.0))), traced.geometry);
  // Black lens parts: the forward estimator's NEE then covers every scoring path (light scattered
  // inside the barrel reaches the detector only by BSDF sampling, a heavy tail that needs ~10× the
  // paths to reach the same error; the adjoint samples it well).
  const PstProblem problem = test::lens_problem(scene, receiver, "lambertian:0.3", first_lens_part, "absorber");
  // tan θ·L > 2R for θ ≥ 14°: no direct light reaches the lens.
  const std::vector<SourceDirection> dirs{{deg_to_rad(16.0), 0.0}, {deg_to_rad(25.0), 0.0}, {deg_to_rad(40.0), 0.0}};
  PstOptions options;
  options.paths_per_angle = 400'000;
  options.max_order = 4;
  const PstCurve fwd = compute_pst(problem, dirs, PstMethod::forward, options);
  options.paths_per_angle = 800'000;
  const PstCurve adj = compute_pst(problem, dirs, PstMethod::adjoint, options);
  double ghost_fwd = 0.0, ghost_adj = 0.0;  // ~1 % of the PST: Fresnel ghosts of baffle light
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const PstPoint &a = fwd.points[i], &b = adj.points[i];
    if (std::getenv("STRAY_DEBUG_LENS"))
      for (const PstPoint* p : {&a, &b})
        std::printf("th %g pst %.4g +- %.3g mech %.3g %.3g %.3g %.3g orders %.3g %.3g %.3g %.3g\n", p->theta_deg, p->pst.mean,
                    p->pst.std_error, p->by_mechanism[0], p->by_mechanism[1], p->by_mechanism[2], p->by_mechanism[3],
                    p->by_order[1], p->by_order[2], p->by_order[3], p->by_order[4]);
    const double sigma = std::hypot(a.pst.std_error, b.pst.std_error);
    EXPECT_GT(a.pst.mean, 0.0);
    EXPECT_LT(a.pst.std_error, 0.1 * a.pst.mean);
    EXPECT_NEAR(a.pst.mean, b.pst.mean, 3 * sigma) << "theta " << rad_to_deg(dirs[i].theta_rad);
    EXPECT_EQ(a.direct.mean, 0.0);
    ghost_fwd += a.by_mechanism[static_cast<int>(Mechanism::ghost)];
    ghost_adj += b.by_mechanism[static_cast<int>(Mechanism::ghost)];
    for (const PstPoint* p : {&a, &b}) {
      const auto& m = p->by_mechanism;
      EXPECT_NEAR(m[0] + m[1] + m[2] + m[3], p->pst.mean, 1e-9 * p->pst.mean);
    }
    EXPECT_LT(std::abs(a.energy.imbalance()), 1e-9 * a.energy.injected);
  }
  EXPECT_GT(ghost_fwd, 0.0);
  EXPECT_GT(ghost_adj, 0.0);
}

TEST(TracedLens, BitIdenticalForAnyThreadCount) {
  TracedLensOptions o;
  const TracedLens traced = place_lens(singlet(), o, 0.012);
  geometry::Mesh mesh = test::mesh_of({test::tube_part("tube", 0.012, 0.0, 0.1, 64)});
  const std::size_t first_lens_part = mesh.parts.size();
  for (const auto& part : traced.mechanics.parts) mesh.parts.push_back(part);
  const Scene scene(mesh, traced.surfaces);
  const Receiver receiver = Receiver::traced_lens(0.012, traced.efl_m, geometry::FocalMask::disk(0.004), traced.geometry);
  const PstProblem problem = test::lens_problem(scene, receiver, "lambertian:0.1", first_lens_part);
  PstOptions options;
  options.paths_per_angle = 5000;
  // 0.5°: direct light through the lens, split (K > 0) and reflected back into the tube.
  const std::vector<SourceDirection> dirs{{deg_to_rad(0.5), 0.0}, {deg_to_rad(20.0), 0.0}};
  for (int ghost_order : {0, 2, 4}) {
    options.max_ghost_order = ghost_order;
    for (PstMethod method : {PstMethod::forward, PstMethod::adjoint}) {
      auto run_with = [&](int threads) {
        tbb::task_arena arena(threads);
        PstCurve c;
        arena.execute([&] { c = compute_pst(problem, dirs, method, options); });
        return c;
      };
      const PstCurve one = run_with(1), two = run_with(2);
      for (std::size_t i = 0; i < dirs.size(); ++i) {
        EXPECT_EQ(one.points[i].pst.mean, two.points[i].pst.mean) << "K " << ghost_order;
        EXPECT_EQ(one.points[i].pst.std_error, two.points[i].pst.std_error) << "K " << ghost_order;
        EXPECT_EQ(one.points[i].by_mechanism, two.points[i].by_mechanism) << "K " << ghost_order;
        EXPECT_EQ(one.points[i].by_order, two.points[i].by_order) << "K " << ghost_order;
        EXPECT_EQ(one.points[i].energy.escaped, two.points[i].energy.escaped) << "K " << ghost_order;
        EXPECT_LT(std::abs(one.points[i].energy.imbalance()), 1e-9 * one.points[i].energy.injected);
      }
      if (method == PstMethod::forward) {
        EXPECT_GT(one.points[0].by_mechanism[static_cast<int>(Mechanism::ghost)], 0.0);
      }
    }
  }
}

TEST(TracedLens, AutomaticApertureAndUntraceableLensesAreInputErrors) {
  // A missing semi-diameter gets the paraxial automatic one (on axis: 1.05 × the marginal height).
  optics::Prescription no_sd = singlet();
  no_sd.surfaces[1].semi_diameter_m.reset();
  TracedLensOptions bare;
  bare.mechanics = false;
  const TracedLens automatic = place_lens(no_sd, bare, 0.01);
  const optics::ParaxialResult para = optics::analyse_paraxial(no_sd, kWavelength);
  EXPECT_NEAR(automatic.surfaces[1].radius_m, 1.05 * std::abs(para.marginal_heights_m[1]), 1e-15);
  TracedLensOptions bad;
  bad.detector_reflectance = 1.5;
  EXPECT_THROW(place_lens(singlet(), bad, 0.01), stray::InputError);
  TracedLensOptions inside;
  inside.image_plane = ImagePlane::distance;
  inside.image_distance_m = 1e-4;  // in front of the lens's lowest point? behind the last vertex but …
  EXPECT_NO_THROW(place_lens(singlet(), inside, 0.01));  // a plane back surface: 0.1 mm behind it is fine
  TracedLensOptions parse;
  EXPECT_THROW(parse_image_plane("focus", "--image-plane", parse), stray::InputError);
  parse_image_plane("97.5", "--image-plane", parse);
  EXPECT_EQ(parse.image_plane, ImagePlane::distance);
  EXPECT_NEAR(parse.image_distance_m, 0.0975, 1e-15);
}

}  // namespace
}  // namespace stray::raytrace
