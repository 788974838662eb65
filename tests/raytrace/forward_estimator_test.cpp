// Forward PST estimator against closed forms (docs/model.md §1).
//  - Bare absorbing tube of radius R and length L (exit disk radius R): only direct light, which
//    must enter the top opening and land in the exit disk: PST_exit(θ) = cos θ·A(R, R, L tan θ)/(πR²),
//    A the overlap area of two circles of radius R at distance L tan θ (cos θ: the beam's
//    cross-section per unit entrance area). Within 3σ and 0.5 % at 6 angles.
//  - The same tube on the focal receiver with the 6°×3° field: all direct light of a star at
//    (θ, ψ) lands at −f·tan θ·(cos ψ, sin ψ); inside the field PST_focal = cos θ·A/A_field,
//    outside it 0.
//  - One Lambertian scatter: a Lambertian disk (radius a, reflectance ρ) facing the exit disk
//    (radius R) from height h, lit at normal incidence from below (θ = 180°): the exit disk receives
//    ρ·E·πa²·F12, F12 the coaxial disk configuration factor
//    F12 = (X − √(X² − 4 r2²/r1²))/2, X = 1 + (1 + r2²)/r1², r1 = a/h, r2 = R/h,
//    so PST = ρ a² F12/R² (a the polygon's equal-area radius). NEE and analog both within 3σ.
//  - Energy accounting in a closed Lambertian can with one opening (the entrance hole; the exit
//    disk as receiver): absorbed + escaped + received (+ truncated, − roulette) = injected to 1e-9.
//  - NEE and analog estimators agree within 3σ on a Lambertian tube; PST ≤ 1 on the exit.
//  - Results are bit-identical for 1 and 2 threads.
#include "raytrace/forward_estimator.h"

#include <cmath>

#include <gtest/gtest.h>
#include <oneapi/tbb/task_arena.h>

#include "core/units.h"
#include "raytrace/material_map.h"
#include "raytrace/test_meshes.h"
#include "raytrace/test_problem.h"

namespace stray::raytrace {
namespace {

constexpr double kR = 0.028, kL = 0.1;

using test::problem_for;

std::vector<SourceDirection> directions_deg(std::initializer_list<double> thetas, double psi_deg = 0) {
  std::vector<SourceDirection> d;
  for (double t : thetas) d.push_back({deg_to_rad(t), deg_to_rad(psi_deg)});
  return d;
}

TEST(ForwardEstimator, BareAbsorbingTubeDirectTransmission) {
  const Scene scene(test::mesh_of({test::tube_part("tube", kR, 0.0, kL, 256)}));
  const PstProblem problem = problem_for(scene, "absorber", Receiver::exit_aperture(kR));
  PstOptions options;
  options.paths_per_angle = 3'000'000;
  const auto dirs = directions_deg({0, 4, 8, 12, 16, 20});
  const PstCurve curve = compute_pst(problem, dirs, PstMethod::forward, options);
  ASSERT_EQ(curve.points.size(), dirs.size());
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const auto& p = curve.points[i];
    const double t = dirs[i].theta_rad;
    const double exact = std::cos(t) * test::circle_overlap_m2(kR, kL * std::tan(t)) / (kPi * kR * kR);
    EXPECT_NEAR(p.pst.mean, exact, 3 * p.pst.std_error + 1e-12) << p.theta_deg;
    EXPECT_NEAR(p.pst.mean, exact, 0.005 * exact) << p.theta_deg;
    EXPECT_EQ(p.scattered.mean, 0.0);
    EXPECT_EQ(p.by_order[0], p.pst.mean);
    EXPECT_LE(p.pst.mean - 3 * p.pst.std_error, 1.0);
  }
}

TEST(ForwardEstimator, FocalReceiverFieldAndMaskOrientation) {
  const Scene scene(test::mesh_of({test::tube_part("tube", kR, 0.0, kL, 256)}));
  const double f = 0.1;
  const auto field = geometry::FocalMask::rectangle(f * std::tan(deg_to_rad(1.5)), f * std::tan(deg_to_rad(3.0)));
  const PstProblem problem = problem_for(scene, "absorber", Receiver::focal_plane(kR, f, field));
  PstOptions options;
  options.paths_per_angle = 400'000;
  // ψ = 0: the image moves along x (half-width 1.5°); ψ = 90°: along y (half-height 3°).
  for (const auto& [theta, psi, inside] : {std::tuple{1.0, 0.0, true}, std::tuple{2.0, 0.0, false},
                                           std::tuple{2.0, 90.0, true}, std::tuple{4.0, 90.0, false}}) {
    const auto dirs = directions_deg({theta}, psi);
    const PstPoint p = compute_pst(problem, dirs, PstMethod::forward, options).points[0];
    const double t = deg_to_rad(theta);
    const double exact = inside ? std::cos(t) * test::circle_overlap_m2(kR, kL * std::tan(t)) / field.area_m2() : 0.0;
    EXPECT_NEAR(p.pst.mean, exact, 3 * p.pst.std_error + 1e-12) << theta << " " << psi;
    if (inside) {
      EXPECT_GT(p.pst.mean, 1.0);  // the lens concentrates the beam onto the small field
    }
  }
}

TEST(ForwardEstimator, SingleLambertianScatterConfigurationFactor) {
  const double a = 0.02, h = 0.05, rho = 0.5;
  const int facets = 256;
  const Scene scene(test::mesh_of({test::annulus_part("disk", 0.0, a, h, facets, false)}));
  const PstProblem problem = problem_for(scene, "lambertian:0.5", Receiver::exit_aperture(kR));
  const double a_eq = a * std::sqrt(facets * std::tan(kPi / facets) / kPi);  // equal-area radius
  const double r1 = a_eq / h, r2 = kR / h;
  const double x = 1 + (1 + r2 * r2) / (r1 * r1);
  const double f12 = 0.5 * (x - std::sqrt(x * x - 4 * r2 * r2 / (r1 * r1)));
  const double exact = rho * a_eq * a_eq * f12 / (kR * kR);
  PstOptions options;
  options.paths_per_angle = 200'000;
  const auto dirs = directions_deg({180});
  const PstPoint nee = compute_pst(problem, dirs, PstMethod::forward, options).points[0];
  const PstPoint analog = compute_pst(problem, dirs, PstMethod::forward_analog, options).points[0];
  EXPECT_NEAR(nee.pst.mean, exact, 3 * nee.pst.std_error);
  EXPECT_NEAR(analog.pst.mean, exact, 3 * analog.pst.std_error);
  EXPECT_LT(nee.pst.rel_error(), 0.01);
  EXPECT_EQ(nee.direct.mean, 0.0);
  EXPECT_DOUBLE_EQ(nee.by_order[1], nee.pst.mean);
  ASSERT_EQ(nee.by_part.size(), 1u);
  EXPECT_EQ(nee.by_part[0].first, "disk");
}

TEST(ForwardEstimator, EnergyAccountingInClosedLambertianCan) {
  const int facets = 64;
  const Scene scene(test::mesh_of({test::tube_part("wall", kR, 0.0, 0.06, facets),
                                   test::annulus_part("cap", 0.01, kR, 0.06, facets, true)}));
  const PstProblem problem = problem_for(scene, "lambertian:0.8", Receiver::exit_aperture(kR));
  const auto dirs = directions_deg({10, 40});
  for (const bool roulette : {false, true}) {
    for (const PstMethod method : {PstMethod::forward_analog, PstMethod::forward}) {
      PstOptions options;
      options.paths_per_angle = 20'000;
      options.max_order = roulette ? 40 : 400;
      options.russian_roulette = roulette;
      const PstCurve curve = compute_pst(problem, dirs, method, options);
      for (const auto& p : curve.points) {
        const EnergyLedger& e = p.energy;
        EXPECT_EQ(e.injected, 20'000.0);
        EXPECT_LT(std::abs(e.imbalance()), 1e-9 * e.injected) << method_name(method) << " rr " << roulette;
        EXPECT_GT(e.absorbed, 0.0);
        EXPECT_GT(e.received, 0.0);
        EXPECT_GT(e.escaped, 0.0);
        if (!roulette) {
          EXPECT_LT(e.truncated, 1e-12 * e.injected);
        }
      }
      if (method == PstMethod::forward_analog && !roulette) {
        // Analog on the exit: the PST is exactly the received power over the aperture area.
        const CollimatedSource source(dirs[0], scene.vertices_m(), kR);
        const double from_ledger = curve.points[0].energy.received * source.disk_area_m2() / (kPi * kR * kR) / 20'000.0;
        EXPECT_NEAR(curve.points[0].pst.mean, from_ledger, 1e-12 * from_ledger);
      }
    }
  }
}

TEST(ForwardEstimator, NextEventAndAnalogAgreeAndPstAtMostOne) {
  const Scene scene(test::mesh_of({test::tube_part("tube", kR, 0.0, kL, 64),
                                   test::annulus_part("vane_1", 0.02, kR, 0.05, 64, true)}));
  const PstProblem problem = problem_for(scene, "lambertian:0.5", Receiver::exit_aperture(kR));
  PstOptions options;
  options.paths_per_angle = 150'000;
  options.max_order = 4;
  const auto dirs = directions_deg({15, 40, 70});
  const PstCurve nee = compute_pst(problem, dirs, PstMethod::forward, options);
  const PstCurve analog = compute_pst(problem, dirs, PstMethod::forward_analog, options);
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const auto& a = nee.points[i].scattered;
    const auto& b = analog.points[i].scattered;
    const double sigma = std::hypot(a.std_error, b.std_error);
    EXPECT_NEAR(a.mean, b.mean, 3 * sigma) << nee.points[i].theta_deg;
    EXPECT_GT(a.mean, 0.0);
    EXPECT_LT(a.std_error, b.std_error);  // NEE is the better estimator here
    for (int k = 1; k <= 2; ++k) EXPECT_GT(nee.points[i].by_order[k], 0.0);
    EXPECT_LE(nee.points[i].pst.mean - 3 * nee.points[i].pst.std_error, 1.0);
    EXPECT_LE(analog.points[i].pst.mean - 3 * analog.points[i].pst.std_error, 1.0);
  }
}

TEST(ForwardEstimator, BitIdenticalForAnyThreadCount) {
  const Scene scene(test::mesh_of({test::tube_part("tube", kR, 0.0, kL, 64),
                                   test::annulus_part("vane_1", 0.02, kR, 0.05, 64, true)}));
  const PstProblem problem = problem_for(scene, "abg:0.002,0.01,2,0.01", Receiver::exit_aperture(kR));
  PstOptions options;
  options.paths_per_angle = 5000;
  const auto dirs = directions_deg({10, 35});
  auto run_with = [&](int threads) {
    tbb::task_arena arena(threads);
    PstCurve c;
    arena.execute([&] { c = compute_pst(problem, dirs, PstMethod::forward, options); });
    return c;
  };
  const PstCurve one = run_with(1), two = run_with(2);
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    EXPECT_EQ(one.points[i].pst.mean, two.points[i].pst.mean);
    EXPECT_EQ(one.points[i].pst.std_error, two.points[i].pst.std_error);
    EXPECT_EQ(one.points[i].by_order, two.points[i].by_order);
  }
}

}  // namespace
}  // namespace stray::raytrace
