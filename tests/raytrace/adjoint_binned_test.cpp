// The binned adjoint (issue 16, docs/model.md §1.11) and its pieces:
//  - DirectionBins: a direction lands in exactly the bins whose θ and ψ ranges contain it, and a
//    bin's solid angle is the closed form (cos θ_lo − cos θ_hi)·Δψ;
//  - EscapeSampler: its density is the one it samples (E[g/p] = ∫g over the hemisphere, for
//    g = cos θ_n: π), and find_entrance_cap finds the lip's opening;
//  - on a bare absorbing tube the exit-side direct part is the closed form
//    cos θ·A(R, R, L tan θ)/(πR²), to a fraction of a percent, close to the cut-off too;
//  - on a vaned Lambertian/ABg tube the binned scattered PST agrees with the forward method's
//    within 3σ (exit and focal receiver), as does the plain adjoint's with a side opening, where
//    the shadow rays that miss the entrance cap do reach the sky (their roulette is unbiased).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/units.h"
#include "raytrace/adjoint_estimator.h"
#include "raytrace/bare_tube_check.h"
#include "raytrace/direction_bins.h"
#include "raytrace/escape_sampler.h"
#include "raytrace/material_map.h"
#include "raytrace/test_meshes.h"
#include "raytrace/test_problem.h"

namespace stray::raytrace {
namespace {

constexpr double kR = 0.028, kL = 0.1;

std::vector<SourceDirection> directions_deg(std::initializer_list<double> thetas, double psi_deg = 20.0) {
  std::vector<SourceDirection> d;
  for (double t : thetas) d.push_back({deg_to_rad(t), deg_to_rad(psi_deg)});
  return d;
}

Eigen::Vector3d direction(double theta_deg, double psi_deg) {
  return SourceDirection{deg_to_rad(theta_deg), deg_to_rad(psi_deg)}.towards_source();
}

std::vector<std::size_t> bins_of(const DirectionBins& bins, const Eigen::Vector3d& s) {
  std::vector<std::size_t> k;
  bins.for_each_bin(s, [&](std::size_t j, double) { k.push_back(j); });
  return k;
}

TEST(DirectionBins, ADirectionLandsInTheBinsThatContainItWithTheClosedFormSolidAngle) {
  const auto dirs = directions_deg({0, 10, 10.5, 90}, 0.0);
  const DirectionBins ring(dirs, deg_to_rad(0.5), 2 * kPi);
  EXPECT_EQ(bins_of(ring, direction(10.2, 137)), std::vector<std::size_t>{1});
  EXPECT_EQ(bins_of(ring, direction(10.3, -20)), std::vector<std::size_t>{2});
  EXPECT_EQ(bins_of(ring, direction(0.1, 50)), std::vector<std::size_t>{0});
  EXPECT_TRUE(bins_of(ring, direction(45, 0)).empty());
  EXPECT_EQ(bins_of(ring, direction(89.9, 200)), std::vector<std::size_t>{3});
  const double h = deg_to_rad(0.25);
  EXPECT_NEAR(ring.solid_angle_sr(0), 2 * kPi * (1 - std::cos(h)), 1e-15);  // clipped at the pole
  EXPECT_NEAR(ring.solid_angle_sr(1), 2 * kPi * (std::cos(deg_to_rad(10) - h) - std::cos(deg_to_rad(10) + h)), 1e-15);

  // A 20° azimuth bin about ψ = 350° takes ψ = 355° and 358° (−2° from atan2: across the wrap),
  // not 5° (15° away) nor 335°.
  const auto wedge_dirs = directions_deg({30}, 350.0);
  const DirectionBins wedge(wedge_dirs, deg_to_rad(1.0), deg_to_rad(20.0));
  EXPECT_EQ(bins_of(wedge, direction(30.2, 355)).size(), 1u);
  EXPECT_EQ(bins_of(wedge, direction(30.2, 358)).size(), 1u);
  EXPECT_TRUE(bins_of(wedge, direction(30.2, 5)).empty());
  EXPECT_TRUE(bins_of(wedge, direction(30.2, 335)).empty());
  EXPECT_NEAR(wedge.solid_angle_sr(0),
              deg_to_rad(20.0) * (std::cos(deg_to_rad(29.5)) - std::cos(deg_to_rad(30.5))), 1e-15);
}

TEST(EscapeSampler, DensityIsTheSampledOneAndTheCapIsTheLipOpening) {
  const Scene scene(test::mesh_of({test::tube_part("tube", kR, 0.0, kL, 128),
                                   test::annulus_part("lip", 0.024, 0.04, kL, 128, true)}));
  const EntranceCap cap = find_entrance_cap(scene);
  // The lip's polygon is circumscribed about 24 mm: its opening lies between 24 mm and 24 mm/cos(π/128).
  EXPECT_GT(cap.radius_m, 0.024);
  EXPECT_LT(cap.radius_m, 0.024 / std::cos(kPi / 128) + 0.04 / std::cos(kPi / 128) / 400 + 1e-9);
  EXPECT_GT(cap.z_m, kL);

  const EscapeSampler sampler(cap);
  // From a wall vertex (normal inwards) and from a point on the axis (normal up): the mean of
  // cos θ_n/p over samples is ∫ cos θ_n dΩ = π; the density returned is pdf() of that direction.
  for (const auto& [x, n] : {std::pair{Eigen::Vector3d(-kR, 0, 0.04), Eigen::Vector3d(1, 0, 0)},
                             std::pair{Eigen::Vector3d(0, 0, 0.0), Eigen::Vector3d(0, 0, 1)}}) {
    Rng rng(7, 1, 2);
    double sum = 0, sum_sq = 0;
    const int n_samples = 400'000;
    for (int i = 0; i < n_samples; ++i) {
      const EscapeSampler::Sample s = sampler.sample(x, n, rng);
      ASSERT_TRUE(s.valid);
      ASSERT_NEAR(s.pdf_sr, sampler.pdf(x, n, s.direction), 1e-12 * s.pdf_sr);
      const double g = std::max(0.0, s.direction.dot(n)) / s.pdf_sr;
      sum += g;
      sum_sq += g * g;
    }
    const double mean = sum / n_samples, sigma = std::sqrt((sum_sq / n_samples - mean * mean) / n_samples);
    EXPECT_NEAR(mean, kPi, 3 * sigma) << "x.z " << x.z();
    EXPECT_LT(sigma / mean, 0.02);
  }
}

TEST(AdjointBinned, BareTubeDirectPartIsTheClosedFormUpToTheCutOff) {
  const Scene scene(test::mesh_of({test::tube_part("tube", kR, 0.0, kL, 256)}));
  const PstProblem problem = test::problem_for(scene, "absorber", Receiver::exit_aperture(kR));
  PstOptions options;
  options.paths_per_angle = 100'000;
  // The cut-off is atan(2R/L) = 29.25°: at 29° less than 0.2 % of the exit still sees the sky.
  const auto dirs = directions_deg({5, 15, 25, 29, 35});
  const PstCurve c = estimate_adjoint_binned(problem, dirs, options);
  ASSERT_EQ(c.method, "adjoint-binned");
  test::expect_bare_tube_direct_closed_form(c, dirs, kR, kL, "binned");
}

void expect_scattered_agreement(const PstProblem& problem, const std::vector<SourceDirection>& dirs, PstMethod method,
                                PstOptions options) {
  options.max_order = 4;
  const PstCurve fwd = compute_pst(problem, dirs, PstMethod::forward, options);
  const PstCurve other = compute_pst(problem, dirs, method, options);
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const auto& a = fwd.points[i].scattered;
    const auto& b = other.points[i].scattered;
    EXPECT_NEAR(a.mean, b.mean, 3 * std::hypot(a.std_error, b.std_error))
        << method_name(method) << " " << problem.receiver.name() << " θ " << fwd.points[i].theta_deg;
    EXPECT_LT(b.rel_error(), 0.15);  // a meaningful comparison, not two noisy zeros
    EXPECT_NEAR(fwd.points[i].direct.mean, other.points[i].direct.mean,
                3 * std::hypot(fwd.points[i].direct.std_error, other.points[i].direct.std_error) + 1e-15);
    std::printf("%s %s θ=%4.1f forward %.4e ± %.1e   %.4e ± %.1e\n", method_name(method), problem.receiver.name(),
                fwd.points[i].theta_deg, a.mean, a.std_error, b.mean, b.std_error);
  }
}

TEST(AdjointBinned, AgreesWithForwardOnVanedTube) {
  // A long tube, so that most adjoint vertices lie deeper than one cap radius and sample escapes.
  const double length = 0.2;
  const Scene scene(test::mesh_of({test::tube_part("tube", kR, 0.0, length, 64),
                                   test::annulus_part("vane_1", 0.02, kR, 0.1, 64, true),
                                   test::annulus_part("lip", 0.024, 0.04, length, 64, true)}));
  PstProblem problem;
  problem.scene = &scene;
  problem.materials = assign_materials({parse_material_rule("vane_*=abg:0.01,0.05,1.8,0.02", "test"),
                                        parse_material_rule("*=lambertian:0.3", "test")},
                                       scene.part_names());
  problem.receiver = Receiver::exit_aperture(kR);
  PstOptions options;
  options.paths_per_angle = 60'000;
  expect_scattered_agreement(problem, directions_deg({5, 20, 40, 60}), PstMethod::adjoint_binned, options);

  const double f = 0.1;
  problem.receiver = Receiver::focal_plane(
      kR, f, geometry::FocalMask::rectangle(f * std::tan(deg_to_rad(1.5)), f * std::tan(deg_to_rad(3.0))));
  // A rectangle is not axially symmetric: the azimuth bin must be given.
  EXPECT_THROW(estimate_adjoint_binned(problem, directions_deg({20}), options), InputError);
  options.bin_psi_rad = deg_to_rad(90.0);
  expect_scattered_agreement(problem, directions_deg({20, 30}), PstMethod::adjoint_binned, options);
}

TEST(AdjointBinned, SideOpeningIsSampledByTheShadowRoulette) {
  // Two tube sections with a 20 mm gap between them: light at 70° enters through the gap.
  const Scene scene(test::mesh_of({test::tube_part("lower", kR, 0.0, 0.04, 64),
                                   test::tube_part("upper", kR, 0.06, kL, 64),
                                   test::annulus_part("lip", 0.024, 0.04, kL, 64, true)}));
  const PstProblem problem = test::problem_for(scene, "lambertian:0.5", Receiver::exit_aperture(kR));
  PstOptions options;
  options.paths_per_angle = 60'000;
  for (PstMethod m : {PstMethod::adjoint, PstMethod::adjoint_binned})
    expect_scattered_agreement(problem, directions_deg({70, 80}), m, options);
}

}  // namespace
}  // namespace stray::raytrace
