// The lumped lens scatter of the ideal lens (raytrace/lens_scatter.h, docs/model.md §5.3) against
// closed forms:
//  - TIS of abg with g = 2 at normal incidence: π A ln(1 + 1/B) (the unit β-disk);
//  - roughness: TIS = (2π (n − 1) σ cos θi/λ)² for N-BK7, 3.5e-5 at σ = 1 nm, 550 nm (MODEL.md);
//  - cleanliness: PAC(300) ≈ 0.025 % (MODEL.md), PAC ∝ 10^(0.926 log10² CL), the diffraction lobe
//    integrates to 1 per unit covered fraction (over the whole β-plane; 1 % left beyond the disk);
//  - the sampler's radial distribution equals the BSDF's: the fraction of samples within r0 of the
//    specular direction is 2π C(r0)/Z, and the adjoint's incoming-direction weights average to
//    ∫ f(d_in → d_out) cos θi dω_in (a uniform-disk quadrature);
//  - a tube in front of the scattering pupil (MODEL.md §5): an absorbing tube of radius a, length
//    L, the source at θ outside the field:
//        PST_focal(θ) = A_ov(a, a, L tan θ)·cos θ/f² · ⟨f(|β(x) − β0|) cos⁴γ(x)⟩_mask,
//    forward and adjoint within 3σ at 5 angles, all of it optics_scatter and in the lens parts.
#include "raytrace/lens_scatter.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>

#include <gtest/gtest.h>
#include <unistd.h>

#include "core/error.h"
#include "core/units.h"
#include "optics/glass_catalog.h"
#include "raytrace/forward_estimator.h"
#include "raytrace/material_map.h"
#include "raytrace/particle_scatter.h"
#include "raytrace/test_meshes.h"

namespace stray::raytrace {
namespace {

constexpr double kLambda = 550e-9;

Eigen::Vector3d down(double theta_deg, double phi_deg = 0) {
  const double t = deg_to_rad(theta_deg), p = deg_to_rad(phi_deg);
  return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), -std::cos(t)};
}

// The tube of the pupil tests: radius kA (= the lens's clear radius), length kL, `facets` walls,
// in front of the ideal lens (f = kF, the 6° × 3° field rectangle as the mask) with the lumped
// scatter `model`, every part `material`.
constexpr double kA = 0.028, kL = 0.1, kF = 0.1;
const double kHx = kF * std::tan(deg_to_rad(3.0)), kHy = kF * std::tan(deg_to_rad(1.5));

Scene tube_scene(int facets) { return Scene(test::mesh_of({test::tube_part("tube", kA, 0.0, kL, facets)})); }

PstProblem pupil_problem(const Scene& scene, const std::string& material, const std::string& model) {
  PstProblem problem;
  problem.scene = &scene;
  problem.materials = assign_materials({parse_material_rule("*=" + material, "test")}, scene.part_names());
  problem.receiver = Receiver::focal_plane(kA, kF, geometry::FocalMask::rectangle(kHx, kHy))
                         .with_lens_scatter(std::make_shared<const LensScatter>(LensScatter::parse(model, "test", kLambda)));
  return problem;
}

TEST(LensScatter, AbgTisIsItsClosedForm) {
  for (const auto& [a, b] : {std::pair{1e-3, 1e-3}, std::pair{2e-4, 1e-4}, std::pair{1e-5, 1e-6}}) {
    const LensScatter s = LensScatter::parse(fmt::format("abg:{},{},2", a, b), "test", kLambda);
    const double exact = kPi * a * std::log(1 + 1 / b);
    EXPECT_NEAR(s.tis(down(0)), exact, 1e-4 * exact) << a << " " << b;
    EXPECT_NEAR(s.specular_transmittance(down(0)), 1 - exact, 1e-4 * exact);
    // The BSDF as given: f = A/(B + r²) at r = |β − β0| = 0.1.
    EXPECT_NEAR(s.eval(down(0), down(rad_to_deg(std::asin(0.1)))), a / (b + 0.01), 1e-5 * a / (b + 0.01));
  }
}

TEST(LensScatter, RoughnessTisIsScalarTheory) {
  const double n = optics::GlassCatalog::standard().index("N-BK7", kLambda);
  const LensScatter one = LensScatter::parse("roughness:1", "test", kLambda);
  const double x = 2 * kPi * (n - 1) * 1e-9 / kLambda;
  EXPECT_NEAR(one.tis(down(0)), x * x, 1e-12);
  EXPECT_NEAR(one.tis(down(0)), 3.5e-5, 0.05e-5);  // MODEL.md's figure
  const LensScatter six = LensScatter::parse("roughness:2,6", "test", kLambda);
  for (double t : {0.0, 20.0, 45.0, 70.0}) {
    const double c = std::cos(deg_to_rad(t));
    EXPECT_NEAR(six.tis(down(t)), 6 * 4 * x * x * c * c, 1e-9 * x * x) << t;
  }
}

TEST(LensScatter, CleanlinessCoveredFractionAndLobe) {
  EXPECT_GT(covered_fraction(300), 2.4e-4);
  EXPECT_LT(covered_fraction(300), 2.7e-4);
  for (double cl : {50.0, 200.0, 500.0, 1000.0}) {
    const double l = std::log10(cl), l0 = std::log10(300.0);
    EXPECT_NEAR(covered_fraction(cl) / covered_fraction(300), std::pow(10.0, 0.926 * (l * l - l0 * l0)),
                1e-9 * covered_fraction(cl) / covered_fraction(300));
  }
  const RadialLobe lobe = particle_diffraction_lobe(kLambda);
  EXPECT_GT(lobe.disk_integral(0), 0.98);
  EXPECT_LE(lobe.disk_integral(0), 1.0 + 1e-3);
  const LensScatter s = LensScatter::parse("cl:300,2", "test", kLambda);
  EXPECT_NEAR(s.tis(down(0)), 2 * covered_fraction(300), 1e-12);
  EXPECT_NEAR(s.tis(down(50)), 2 * covered_fraction(300), 1e-12);
  EXPECT_NEAR(s.specular_transmittance(down(0)), 1 - 4 * covered_fraction(300), 1e-12);
}

TEST(LensScatter, TableReadsBothColumnsAndExtrapolatesAsStated) {
  const std::string dir = ::testing::TempDir();
  const std::string file = dir + "/lens_scatter_table_" + std::to_string(::getpid()) + ".csv";
  {
    std::ofstream out(file);
    out << "# measured\nangle_deg,bsdf_sr\n1,10\n10,0.1\n30,0.01\n";
  }
  const LensScatter s = LensScatter::parse("table:" + file, "test", kLambda);
  const RadialLobe& lobe = s.term(0).lobe;
  const double r1 = std::sin(deg_to_rad(1)), r10 = std::sin(deg_to_rad(10)), r30 = std::sin(deg_to_rad(30));
  EXPECT_DOUBLE_EQ(lobe.eval(0.5 * r1), 10.0);  // flat below the first point
  EXPECT_NEAR(lobe.eval(std::sqrt(r1 * r10)), 1.0, 1e-12);  // power law between points
  const double p = std::log(0.1) / std::log(r30 / r10);
  EXPECT_NEAR(lobe.eval(0.9), 0.01 * std::pow(0.9 / r30, p), 1e-12);  // the last slope continued
  EXPECT_NEAR(s.tis(down(0)), lobe.disk_integral(0), 1e-6 * lobe.disk_integral(0));
  {
    std::ofstream out(file);
    out << "delta_beta,bsdf_sr\n0.1,1\n0.05,2\n";
  }
  try {
    LensScatter::parse("table:" + file, "--lens-scatter", kLambda);
    FAIL() << "decreasing delta_beta accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":3:"), std::string::npos) << e.what();
  }
  std::remove(file.c_str());
}

TEST(LensScatter, BadModelsAreInputErrors) {
  for (const char* bad : {"abg:-1,1,2", "abg:1,0,2", "abg:1e-3,1e-3", "roughness:0", "roughness:1,0", "cl:0.5",
                          "cl:2000", "speckle:1", "abg:1e-3,1e-3,2+", "none+cl:300", "abg:10,1e-6,2",
                          "table:/no/such/file.csv", "roughness:nan", "cl:300+cl:300"})
    EXPECT_THROW(LensScatter::parse(bad, "--lens-scatter", kLambda), InputError) << bad;
}

TEST(LensScatter, SamplerMatchesTheBsdf) {
  const LensScatter s = LensScatter::parse("abg:1e-3,1e-4,2+roughness:3,1,0.05,-3", "test", kLambda);
  for (double theta : {0.0, 40.0}) {
    const Eigen::Vector3d d_in = down(theta);
    const double th = deg_to_rad(theta);
    const double r0 = 0.02;  // the circle of radius r0 about β0 lies inside the unit disk
    double expected = 0.0;
    for (std::size_t i = 0; i < s.term_count(); ++i) {
      const auto& t = s.term(i);
      expected += t.total(th) * 2 * kPi * t.lobe.radial_integral(r0) / t.lobe_disk(th);
    }
    expected /= s.tis(d_in);
    const int n = 200'000;
    int inside = 0;
    Rng rng(7, static_cast<std::uint64_t>(theta));
    for (int k = 0; k < n; ++k) {
      const LensScatter::Sample smp = s.sample(d_in, rng);
      ASSERT_TRUE(smp.valid);
      EXPECT_NEAR(smp.pdf_sr, s.pdf(d_in, smp.direction), 1e-12 * smp.pdf_sr);
      if (std::hypot(smp.direction.x() - d_in.x(), smp.direction.y() - d_in.y()) < r0) ++inside;
    }
    const double frac = static_cast<double>(inside) / n;
    EXPECT_NEAR(frac, expected, 4 * std::sqrt(expected * (1 - expected) / n)) << theta;
  }
}

TEST(LensScatter, IncomingWeightsAverageToTheAdjointIntegral) {
  const LensScatter s = LensScatter::parse("roughness:2,1,0.05,-2.5+abg:1e-3,1e-2,2", "test", kLambda);
  const Eigen::Vector3d d_out = down(35, 20);
  Rng rng(11);
  const int n = 200'000;
  double sum = 0.0, sum_sq = 0.0;
  for (int k = 0; k < n; ++k) {
    const LensScatter::Incoming in = s.sample_incoming(d_out, rng);
    ASSERT_TRUE(in.valid);
    sum += in.weight, sum_sq += in.weight * in.weight;
  }
  const double mean = sum / n, se = std::sqrt((sum_sq / n - mean * mean) / n);
  // ∫ f(d_in → d_out) cos θi dω_in = ∫_{|β|≤1} f d²β_in: polar quadrature about β_out.
  const Eigen::Vector2d b_out(d_out.x(), d_out.y());
  double exact = 0.0;
  const int nr = 4000, nphi = 720;
  for (int i = 0; i < nr; ++i) {
    const double u0 = static_cast<double>(i) / nr, u1 = static_cast<double>(i + 1) / nr;
    const double r_a = 2 * std::pow(u0, 3), r_b = 2 * std::pow(u1, 3), r = 0.5 * (r_a + r_b);
    for (int j = 0; j < nphi; ++j) {
      const double phi = 2 * kPi * (j + 0.5) / nphi;
      const Eigen::Vector2d b = b_out + r * Eigen::Vector2d(std::cos(phi), std::sin(phi));
      if (b.squaredNorm() > 1) continue;
      const Eigen::Vector3d d_in(b.x(), b.y(), -std::sqrt(1 - b.squaredNorm()));
      exact += s.eval(d_in, d_out) * r * (r_b - r_a) * 2 * kPi / nphi;
    }
  }
  EXPECT_NEAR(mean, exact, 3 * se + 2e-3 * exact);
}

// The closed form of the tube in front of the scattering pupil, for both estimators.
TEST(LensScatter, TubeInFrontOfTheScatteringPupil) {
  const Scene scene = tube_scene(256);
  const PstProblem problem = pupil_problem(scene, "absorber", "abg:2e-3,4e-4,2+roughness:3");
  const LensScatter* lens = problem.receiver.lens_scatter();
  std::vector<SourceDirection> dirs;
  for (double t : {5.0, 8.0, 12.0, 18.0, 25.0}) dirs.push_back({deg_to_rad(t), deg_to_rad(30.0)});
  PstOptions options;
  options.paths_per_angle = 300'000;
  const PstCurve fwd = compute_pst(problem, dirs, PstMethod::forward, options);
  const PstCurve adj = compute_pst(problem, dirs, PstMethod::adjoint, options);
  // The binned adjoint samples escapes from the pupil: its bin average (0.5° × 10°) is the closed
  // form's value within 3σ and 1 % (the curvature of the curve over the bin).
  PstOptions binned_options = options;
  binned_options.bin_psi_rad = deg_to_rad(10.0);
  const PstCurve bin = compute_pst(problem, dirs, PstMethod::adjoint_binned, binned_options);
  const double hx = kHx, hy = kHy;
  const std::vector<std::string> names = problem.tally_part_names();
  ASSERT_EQ(names.size(), 3u);
  EXPECT_EQ(names[1], "lens_scatter:abg:2e-3,4e-4,2");
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    const Eigen::Vector3d d0 = -dirs[k].towards_source();
    // ⟨f cos⁴γ⟩ over the mask by the midpoint rule.
    const int n = 300;
    double avg = 0.0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double x = -hx + 2 * hx * (i + 0.5) / n, y = -hy + 2 * hy * (j + 0.5) / n;
        const Eigen::Vector3d d = Eigen::Vector3d(x, y, -kF).normalized();
        avg += lens->eval(d0, d) * std::pow(-d.z(), 4);
      }
    avg /= n * n;
    const double t = dirs[k].theta_rad;
    const double exact = test::circle_overlap_m2(kA, kL * std::tan(t)) * std::cos(t) / (kF * kF) * avg;
    const PstPoint& b = bin.points[k];
    EXPECT_NEAR(b.pst.mean, exact, 3 * b.pst.std_error + 0.01 * exact) << "binned " << b.theta_deg;
    EXPECT_LT(b.pst.std_error, 0.05 * exact) << "binned " << b.theta_deg;
    std::printf("θ=%4.1f closed form %.4e  adjoint %.4e ± %.1e  binned %.4e ± %.1e\n", b.theta_deg, exact,
                adj.points[k].pst.mean, adj.points[k].pst.std_error, b.pst.mean, b.pst.std_error);
    for (const PstCurve* c : {&fwd, &adj}) {
      const PstPoint& p = c->points[k];
      EXPECT_NEAR(p.pst.mean, exact, 3 * p.pst.std_error) << c->method << " " << p.theta_deg;
      EXPECT_LT(p.pst.std_error, 0.05 * exact) << c->method << " " << p.theta_deg;
      EXPECT_NEAR(p.by_mechanism[static_cast<std::size_t>(Mechanism::optics_scatter)], p.pst.mean, 1e-12 * exact);
      EXPECT_NEAR(p.by_part[1].second + p.by_part[2].second, p.pst.mean, 1e-9 * exact);
      EXPECT_GT(p.by_part[2].second, 0.0);
    }
  }
}

// docs/model.md §5.4 reuses the traced light at another cleanliness level: a cl term's share must
// scale exactly with the covered fraction, path by path (same seed), in both estimators, on a
// Lambertian tube (light reaching the pupil both directly and from the wall). Russian roulette is
// off: its decisions depend on the throughput, so with it the share scales only on average.
TEST(LensScatter, ParticleShareScalesWithTheCoveredFraction) {
  const Scene scene = tube_scene(64);
  std::vector<SourceDirection> dirs{{deg_to_rad(10.0), 0.0}, {deg_to_rad(40.0), 0.0}};
  PstOptions options;
  options.paths_per_angle = 20'000;
  options.russian_roulette = false;
  auto share = [&](double level, PstMethod method) {
    const PstProblem problem = pupil_problem(scene, "lambertian:0.1", fmt::format("cl:{}", level));
    const PstCurve c = compute_pst(problem, dirs, method, options);
    return std::vector<double>{c.points[0].by_part[1].second, c.points[1].by_part[1].second};
  };
  const double ratio = covered_fraction(600) / covered_fraction(300);
  for (PstMethod m : {PstMethod::forward, PstMethod::adjoint}) {
    const auto a = share(300, m), b = share(600, m);
    for (std::size_t k = 0; k < a.size(); ++k) {
      ASSERT_GT(a[k], 0.0) << method_name(m) << " " << k;
      EXPECT_NEAR(b[k] / a[k], ratio, 1e-9 * ratio) << method_name(m) << " " << k;
    }
  }
}

// Baffle light through the pupil: a Lambertian tube whose wall the field sees, the source beyond
// the direct cut-off (only wall light reaches the pupil). Forward (disk next-event estimation and
// the continued path, balance heuristic) and adjoint (the pupil's scattered branch) agree on the
// optics_scatter share within 3σ; with max_order 0 neither scores any lens scatter (it is a
// scatter event).
TEST(LensScatter, WallLightThroughThePupilForwardEqualsAdjoint) {
  const Scene scene = tube_scene(64);
  const PstProblem problem = pupil_problem(scene, "lambertian:0.3", "abg:1e-3,1e-3,2+cl:500");
  std::vector<SourceDirection> dirs{{deg_to_rad(40.0), 0.0}, {deg_to_rad(70.0), 0.0}};
  PstOptions options;
  options.paths_per_angle = 200'000;
  const PstCurve fwd = compute_pst(problem, dirs, PstMethod::forward, options);
  const PstCurve adj = compute_pst(problem, dirs, PstMethod::adjoint, options);
  constexpr auto kOptics = static_cast<std::size_t>(Mechanism::optics_scatter);
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    const double f = fwd.points[k].by_mechanism[kOptics], a = adj.points[k].by_mechanism[kOptics];
    ASSERT_GT(f, 0.0);
    // The optics share's error: bounded by the total's (the same paths carry both parts).
    const double se = std::hypot(fwd.points[k].pst.std_error, adj.points[k].pst.std_error);
    EXPECT_NEAR(f, a, 3 * se) << dirs[k].theta_rad;
  }
  options.max_order = 0;
  options.paths_per_angle = 20'000;
  for (PstMethod m : {PstMethod::forward, PstMethod::adjoint}) {
    const PstCurve c = compute_pst(problem, dirs, m, options);
    for (const auto& p : c.points) EXPECT_EQ(p.pst.mean, 0.0) << method_name(m);
  }
}

}  // namespace
}  // namespace stray::raytrace
