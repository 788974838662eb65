// Scatter on the surfaces of a traced lens (raytrace/surface_scatter.h, lens_path.cpp, docs/model.md
// §5.5) against closed forms:
//  - TIS of each side: transmitted roughness (2π (n − 1) σ cos θi/λ)², reflected (4π n_i σ cos θi/λ)²
//    in the medium n_i of the incident light; particles PAC on both sides, PAC absorbed; an ABg BSDF
//    as given about the side's specular direction; SURFACES refused, "none" is no scatter.
//  - The aimed directions (sample_field) land, traced exactly through the rest of the lens, at the
//    mask point they were aimed at, within the lens's own aberrations, from every surface of a
//    doublet; field_pdf is the density sample_field draws with.
//  - An absorbing tube in front of a plano-convex lens, plane side first, both surfaces AR-coated to
//    R = 0, the plane scattering f_g(r_g) = A/(B + r_g²) in the glass: a glass direction β_g carries
//    the light of the air direction β_a = n β_g (Snell at the plane), so d²β_a = n² d²β_g and the
//    lens sees the lumped air BSDF f_a(β_a) = f_g(|β_a − β0|/n)/n²; the lumped closed form
//        PST_focal(θ) = A_ov(a, a, L tan θ)·cos θ/f² · ⟨f_a(β(x)) cos⁴γ(x)⟩_mask
//    holds at 5 angles within 3σ plus the thin-lens mapping's 1 %, forward (aimed NEE + the scatter
//    roulette, MIS) and adjoint (its forward pass takes all lens-surface scatter); it is all
//    optics_scatter, all in the plane's part.
//  - On a Lambertian tube in front of a scattering uncoated singlet with its barrel (baffle light,
//    ghosts, lens-part scatter and surface scatter together): forward with NEE, forward without it
//    (the scatter roulette alone) and the adjoint agree within 3σ; the energy ledger balances to 1e-9;
//    the result is bit-identical for 1 and 2 threads.
#include "raytrace/surface_scatter.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include <gtest/gtest.h>
#include <oneapi/tbb/task_arena.h>

#include "core/error.h"
#include "core/units.h"
#include "optics/glass_catalog.h"
#include "raytrace/forward_estimator.h"
#include "raytrace/forward_path.h"
#include "raytrace/material_map.h"
#include "raytrace/particle_scatter.h"
#include "raytrace/lens_test_problem.h"
#include "raytrace/test_meshes.h"
#include "raytrace/traced_lens.h"

namespace stray::raytrace {
namespace {

constexpr double kLambda = 550e-9;

double bk7() { return optics::GlassCatalog::standard().index("N-BK7", kLambda); }

optics::Surface surface(double radius_m, double thickness_m, const char* material, double sd_m,
                        std::string scatter = "", std::optional<double> coating = std::nullopt) {
  optics::Surface s;
  s.curvature_per_m = std::isinf(radius_m) ? 0.0 : 1.0 / radius_m;
  s.thickness_m = thickness_m;
  s.material = optics::material_from_name(material, optics::GlassCatalog::standard());
  s.semi_diameter_m = sd_m;
  s.scatter = std::move(scatter);
  s.coating_reflectance = coating;
  return s;
}

Eigen::Vector3d down(double theta_deg) {
  const double t = deg_to_rad(theta_deg);
  return {std::sin(t), 0.0, -std::cos(t)};
}

TEST(SurfaceScatter, EachSideHasItsTis) {
  const double n = bk7(), sigma = 2e-9;
  const auto s = SurfaceScatter::parse("roughness:2", "test", kLambda, {}, 1.0, n);
  ASSERT_TRUE(s);
  OpticalSurface plane;
  plane.index_above = 1.0;
  plane.index_below = n;
  plane.scatter = s;
  plane.radius_m = 0.01;
  const Eigen::Vector3d p(0, 0, 0);
  for (double th : {0.0, 20.0, 50.0}) {
    const double c = std::cos(deg_to_rad(th));
    const Eigen::Vector3d d_in = down(th);
    // Transmitted: the refracted direction, Snell in the plane.
    const double sin_t = std::sin(deg_to_rad(th)) / n;
    const Eigen::Vector3d d_t(sin_t, 0, -std::sqrt(1 - sin_t * sin_t));
    const double t_exact = std::pow(2 * kPi * (n - 1) * sigma * c / kLambda, 2);
    EXPECT_NEAR(scatter_side(plane, p, d_in, d_t, false).in.tis, t_exact, 1e-12 * t_exact) << th;
    // Reflected from above (in air) and from below (in the glass).
    const Eigen::Vector3d d_r(d_in.x(), 0, -d_in.z());
    const double r_air = std::pow(4 * kPi * sigma * c / kLambda, 2);
    EXPECT_NEAR(scatter_side(plane, p, d_in, d_r, true).in.tis, r_air, 1e-12 * r_air);
    const double r_glass = std::pow(4 * kPi * n * sigma * c / kLambda, 2);
    EXPECT_NEAR(scatter_side(plane, p, Eigen::Vector3d(d_in.x(), 0, -d_in.z()), d_in, true).in.tis, r_glass,
                1e-12 * r_glass);
    EXPECT_NEAR(scatter_side(plane, p, d_in, d_t, false).specular, 1 - t_exact, 1e-15);
  }
  // Particles: PAC on both sides, PAC more absorbed.
  const auto cl = SurfaceScatter::parse("cl:300", "test", kLambda, {}, 1.0, n);
  plane.scatter = cl;
  const double pac = covered_fraction(300);
  const ScatterSide side = scatter_side(plane, p, down(30), down(30), false);
  EXPECT_NEAR(side.in.tis, pac, 1e-12 * pac);
  EXPECT_NEAR(side.specular, 1 - 2 * pac, 1e-15);
  EXPECT_NEAR(scatter_side(plane, p, down(30), Eigen::Vector3d(down(30).x(), 0, -down(30).z()), true).in.tis, pac, 1e-12 * pac);
  // ABg as given about the side's specular direction, in the local tangent-plane cosines.
  plane.scatter = SurfaceScatter::parse("abg:1e-3,1e-3,2", "test", kLambda, {}, 1.0, n);
  const ScatterSide abg = scatter_side(plane, p, down(10), down(6), false);
  const Eigen::Vector3d out = down(9);
  const Eigen::Vector3d local = abg.frame.to_local(out);
  const double r = std::abs(std::sin(deg_to_rad(9)) - std::sin(deg_to_rad(6)));
  EXPECT_NEAR(abg.model->eval(abg.in, local), 1e-3 / (1e-3 + r * r), 1e-5 / (1e-3 + r * r));  // the lobe's tabulation
  EXPECT_FALSE(SurfaceScatter::parse("none", "test", kLambda, {}, 1.0, n));
  EXPECT_THROW(SurfaceScatter::parse("cl:300,2", "test", kLambda, {}, 1.0, n), InputError);
  EXPECT_THROW(SurfaceScatter::parse("roughness:1,3", "test", kLambda, {}, 1.0, n), InputError);
  EXPECT_THROW(SurfaceScatter::parse("roughness:1", "test", kLambda, {}, 1.0, 1.0), InputError);
}

// A cemented doublet (AC254-100-A-like) with every surface scattering.
optics::Prescription doublet(const std::string& scatter) {
  optics::Prescription p;
  p.name = "doublet";
  p.surfaces.push_back(surface(0.06275, 0.004, "N-BK7", 0.0127, scatter));
  p.surfaces.push_back(surface(-0.04571, 0.0025, "SF5", 0.0127, scatter));
  p.surfaces.push_back(surface(-0.18888, 0.0971, "air", 0.0127, scatter));
  return p;
}

// A cemented interface holds no particles: the run-wide default drops its cl terms there, a lens
// file's cl term there is refused.
TEST(SurfaceScatter, NoParticlesInACementedInterface) {
  EXPECT_EQ(SurfaceScatter::without_particles("roughness:1+cl:300"), "roughness:1");
  EXPECT_EQ(SurfaceScatter::without_particles("cl:300+abg:1e-4,1e-3,2+cl:100"), "abg:1e-4,1e-3,2");
  EXPECT_EQ(SurfaceScatter::without_particles("cl:300"), "none");
  TracedLensOptions o;
  o.mechanics = false;
  o.surface_scatter = "roughness:1+cl:300";
  const TracedLens lens = place_lens(doublet(""), o, 0.01);
  ASSERT_TRUE(lens.surfaces[1].scatter);
  EXPECT_EQ(lens.surfaces[0].scatter->description, "roughness:1+cl:300");
  EXPECT_EQ(lens.surfaces[1].scatter->description, "roughness:1");  // N-BK7 | SF5
  EXPECT_EQ(lens.surfaces[2].scatter->description, "roughness:1+cl:300");
  EXPECT_THROW(place_lens(doublet("cl:300"), TracedLensOptions{}, 0.01), InputError);
}

TEST(SurfaceScatter, AimedDirectionsLandWhereTheyWereAimed) {
  TracedLensOptions o;
  o.mechanics = false;
  o.image_plane = ImagePlane::paraxial;
  const TracedLens lens = place_lens(doublet("roughness:1"), o, 0.01);
  ASSERT_EQ(lens.surfaces.size(), 4u);
  const double f = lens.efl_m;
  const geometry::FocalMask mask = geometry::FocalMask::rectangle(f * std::tan(deg_to_rad(2.0)), f * std::tan(deg_to_rad(1.0)));
  const Scene scene(geometry::Mesh{}, lens.surfaces);
  PstProblem problem;
  problem.scene = &scene;
  problem.receiver = Receiver::traced_lens(0.01, f, mask, lens.geometry);
  Rng rng(7, 1, 0);
  for (std::size_t k = 0; k + 1 < lens.surfaces.size(); ++k) {
    const OpticalSurface& s = lens.surfaces[k];
    ASSERT_TRUE(aims_at_field(s)) << k;
    double worst = 0.0;
    int landed = 0;
    for (int i = 0; i < 200; ++i) {
      // A point on the surface (5 mm off axis), the aim, the exact trace.
      const double y = 0.005 * (2 * rng.uniform() - 1);
      const Eigen::Vector3d p(0.003, y, s.z_at(std::hypot(0.003, y)));
      Rng draw = rng;
      const FieldLink link = sample_field(s, mask, p, draw);
      ASSERT_TRUE(link.valid);
      const Eigen::Vector2d m = mask.sample_uniform(rng.uniform(), rng.uniform());
      EXPECT_NEAR(field_pdf(s, mask, p, link.direction), link.pdf_sr, 1e-9 * link.pdf_sr);
      Ray ray{p, link.direction, kOpticalTnearM};
      bool reflected = false;
      Rng chain(1, 2, static_cast<std::uint64_t>(i));
      ChainEnd e;
      for (int tries = 0; tries < 50; ++tries) {  // a Fresnel reflection on the way: try again
        Ray r = ray;
        reflected = false;
        e = follow_optics(problem, r, chain, reflected);
        if (!reflected) break;
      }
      if (e.kind != ChainEnd::Kind::detector || reflected) continue;
      ++landed;
      worst = std::max(worst, (e.point.head<2>() - m).norm());
    }
    EXPECT_GT(landed, 150) << "surface " << k;
    // The doublet's aberrations over a 10 mm beam at ≤ 2.3°: below 2 % of the field.
    EXPECT_LT(worst, 0.02 * f * std::tan(deg_to_rad(2.0))) << "surface " << k;
  }
}

TEST(SurfaceScatter, TubeInFrontOfAScatteringPlaneHasTheLumpedClosedForm) {
  constexpr double kA = 0.005, kL = 0.04;
  const double n = bk7();
  constexpr double kAbgA = 2e-3, kAbgB = 4e-4;
  optics::Prescription pc;
  pc.name = "plano-convex";
  pc.surfaces.push_back(surface(INFINITY, 0.004, "N-BK7", 0.008, fmt::format("abg:{},{},2", kAbgA, kAbgB), 0.0));
  pc.surfaces.push_back(surface(-0.05168, 0.095, "air", 0.008, "", 0.0));
  TracedLensOptions o;
  o.image_plane = ImagePlane::paraxial;
  o.detector_reflectance = 0.0;
  const TracedLens lens = place_lens(pc, o, kA);
  const double f = lens.efl_m;
  const double hx = f * std::tan(deg_to_rad(3.0)), hy = f * std::tan(deg_to_rad(1.5));
  // The tube with a black base plate (no light passes under its rim), then the lens's black barrel
  // and its flange, whose hole (the exit radius) lies δ = 0.1 mm below the exit plane: the lit area
  // is that of the entrance disk and the hole, A_ov(a, a, (L + δ) tan θ) (the exit disk between
  // them contains their overlap).
  geometry::Mesh mesh = test::mesh_of({test::tube_part("tube", kA, 0.0, kL, 256), test::annulus_part("base", kA, 0.012, 0.0, 256, true)});
  const double delta = std::min(0.5 * o.gap_m, 1e-4);
  for (const auto& part : lens.mechanics.parts) mesh.parts.push_back(part);
  const Scene scene(mesh, lens.surfaces);
  const PstProblem problem = test::lens_problem(scene, Receiver::traced_lens(kA, f, geometry::FocalMask::rectangle(hx, hy), lens.geometry),
                                        "absorber", 2, "absorber");
  std::vector<SourceDirection> dirs;
  for (double t : {4.0, 6.0, 8.0, 10.0, 12.0}) dirs.push_back({deg_to_rad(t), 0.0});
  PstOptions options;
  options.paths_per_angle = 400'000;
  const PstCurve fwd = compute_pst(problem, dirs, PstMethod::forward, options);
  const PstCurve adj = compute_pst(problem, dirs, PstMethod::adjoint, options);
  const int plane_part = static_cast<int>(scene.mesh_part_count());
  ASSERT_EQ(scene.part_name(plane_part), "lens_s1");
  const std::size_t term_part = problem.surface_term_part(plane_part, 0);  // its one term's tally part
  ASSERT_EQ(problem.tally_part_names().at(term_part), fmt::format("lens_s1:abg:{},{},2", kAbgA, kAbgB));
  ASSERT_EQ(problem.tally_part_count(), scene.part_count() + 1);
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    const Eigen::Vector2d beta0(-std::sin(dirs[k].theta_rad), 0.0);  // the light's own direction cosines
    const int m = 300;
    double avg = 0.0;
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) {
        const double x = -hx + 2 * hx * (i + 0.5) / m, y = -hy + 2 * hy * (j + 0.5) / m;
        const Eigen::Vector3d d = Eigen::Vector3d(x, y, -f).normalized();
        const double r_g = (d.head<2>() - beta0).norm() / n;
        avg += kAbgA / (kAbgB + r_g * r_g) / (n * n) * std::pow(-d.z(), 4);
      }
    avg /= m * m;
    const double t = dirs[k].theta_rad;
    const double exact = test::circle_overlap_m2(kA, (kL + delta) * std::tan(t)) * std::cos(t) / (f * f) * avg;
    for (const PstCurve* c : {&fwd, &adj}) {
      const PstPoint& p = c->points[k];
      if (std::getenv("STRAY_DEBUG_LENS"))
        std::printf("%s th %g exact %.4g pst %.4g +- %.3g direct %.3g mech %.3g %.3g %.3g %.3g orders %.3g %.3g %.3g\n",
                    c->method.c_str(), p.theta_deg, exact, p.pst.mean, p.pst.std_error, p.direct.mean, p.by_mechanism[0],
                    p.by_mechanism[1], p.by_mechanism[2], p.by_mechanism[3], p.by_order[0], p.by_order[1], p.by_order[2]);
      EXPECT_NEAR(p.pst.mean, exact, 3 * p.pst.std_error + 0.01 * exact) << c->method << " " << p.theta_deg;
      EXPECT_LT(p.pst.std_error, 0.05 * exact) << c->method << " " << p.theta_deg;
      EXPECT_NEAR(p.by_mechanism[static_cast<std::size_t>(Mechanism::optics_scatter)], p.pst.mean, 1e-9 * exact);
      EXPECT_NEAR(p.by_part[term_part].second, p.pst.mean, 1e-9 * exact);
    }
  }
}

// A scattering uncoated singlet with its barrel behind a tube: `tube` the tube's material.
struct SingletRig {
  TracedLens lens;
  geometry::Mesh mesh;
  std::unique_ptr<Scene> scene;
  PstProblem problem;
  SingletRig(const std::string& scatter, const std::string& tube) {
    optics::Prescription singlet;
    singlet.name = "singlet";
    singlet.surfaces.push_back(surface(0.05168, 0.004, "N-BK7", 0.0127));
    singlet.surfaces.push_back(surface(INFINITY, 0.0962, "air", 0.0127));
    TracedLensOptions o;  // uncoated, 3 % detector reflectance, barrel and edges
    o.surface_scatter = scatter;
    lens = place_lens(singlet, o, 0.012);
    mesh = test::mesh_of({test::tube_part("tube", 0.012, 0.0, 0.1, 128), test::annulus_part("base", 0.012, 0.02, 0.0, 128, true)});
    const std::size_t first_lens_part = mesh.parts.size();
    for (const auto& part : lens.mechanics.parts) mesh.parts.push_back(part);
    scene = std::make_unique<Scene>(mesh, lens.surfaces);
    const double f = lens.efl_m;
    const Receiver receiver = Receiver::traced_lens(
        0.012, f, geometry::FocalMask::rectangle(f * std::tan(deg_to_rad(1.5)), f * std::tan(deg_to_rad(3.0))), lens.geometry);
    problem = test::lens_problem(*scene, receiver, tube, first_lens_part, "absorber");
  }
  // The share of the two lens surfaces' scatter terms (lens_s1:…, lens_s2:…, after the scene's parts).
  double surface_share(const PstPoint& p) const {
    double sum = 0.0;
    for (std::size_t k = scene->part_count(); k < p.by_part.size(); ++k) sum += p.by_part[k].second;
    EXPECT_EQ(p.by_part.size(), scene->part_count() + 4);  // two terms on each surface
    EXPECT_EQ(p.by_part.back().first, "lens_s2:cl:600");
    return sum;
  }
};

void expect_balanced(const PstPoint& p) {
  const auto& m = p.by_mechanism;
  EXPECT_NEAR(m[0] + m[1] + m[2] + m[3], p.pst.mean, 1e-9 * p.pst.mean);
}

// Direct light on the lens (6°, black tube): the aimed NEE with MIS against the scatter roulette
// alone (forward-analog), the ghosts of the scattered light included.
TEST(SurfaceScatter, AimedScatterAgreesWithTheScatterRouletteAlone) {
  const SingletRig rig("roughness:20,1,0.2+cl:600", "absorber");
  ASSERT_TRUE(rig.lens.scatters());
  const std::vector<SourceDirection> dirs{{deg_to_rad(6.0), 0.0}, {deg_to_rad(8.0), deg_to_rad(40.0)}};
  PstOptions options;
  options.paths_per_angle = 200'000;
  options.max_order = 3;
  const PstCurve fwd = compute_pst(rig.problem, dirs, PstMethod::forward, options);
  options.paths_per_angle = 3'000'000;  // it finds the field by chance
  const PstCurve analog = compute_pst(rig.problem, dirs, PstMethod::forward_analog, options);
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const PstPoint &a = fwd.points[i], &g = analog.points[i];
    if (std::getenv("STRAY_DEBUG_LENS"))
      for (const PstPoint* p : {&a, &g})
        std::printf("th %g pst %.4g +- %.3g mech %.3g %.3g %.3g %.3g surfaces %.3g\n", p->theta_deg, p->pst.mean,
                    p->pst.std_error, p->by_mechanism[0], p->by_mechanism[1], p->by_mechanism[2], p->by_mechanism[3],
                    rig.surface_share(*p));
    EXPECT_GT(rig.surface_share(a), 0.9 * a.pst.mean);
    EXPECT_LT(a.pst.std_error, 0.04 * a.pst.mean);
      EXPECT_LT(a.pst.std_error, 0.5 * g.pst.std_error);  // the aim pays, at 1/15 of the paths
    EXPECT_NEAR(a.pst.mean, g.pst.mean, 3 * std::hypot(a.pst.std_error, g.pst.std_error)) << i;
    for (const PstPoint* p : {&a, &g}) {
      expect_balanced(*p);
      EXPECT_LT(std::abs(p->energy.imbalance()), 1e-9 * p->energy.injected);
    }
  }
}

// The adjoint's forward pass scores only light that scatters at a lens surface once the path's first
// scatter was lit directly (a mesh-vertex connection's MIS weight once replaced that zero and let
// glossy baffle light through twice): behind a glossy tube its `baffle` mechanism (baffle scatter
// only) is exactly 0 at 6° (direct light on the lens: ghosts of it reach the wall through the
// optics, legitimately this pass's) and at 20°, where all of it lies in the surfaces' term parts.
TEST(SurfaceScatter, TheAdjointsForwardPassScoresOnlyLensSurfaceScatterOfDirectlyLitLight) {
  const SingletRig rig("roughness:20,1,0.05+cl:600", "abg:1e-2,1e-3,2,0.5");
  const std::vector<SourceDirection> dirs{{deg_to_rad(6.0), 0.0}, {deg_to_rad(20.0), 0.0}};
  PstOptions options;
  options.paths_per_angle = 100'000;
  options.max_order = 3;
  options.first_scatter_through_optics_only = true;
  const PstCurve pass = estimate_forward(rig.problem, dirs, options, true);
  for (const PstPoint& p : pass.points) {
    EXPECT_GT(p.pst.mean, 0.0);
    EXPECT_EQ(p.by_mechanism[static_cast<std::size_t>(Mechanism::baffle)], 0.0) << p.theta_deg;
  }
  EXPECT_NEAR(rig.surface_share(pass.points[1]), pass.points[1].pst.mean, 1e-12 * pass.points[1].pst.mean);
}

// Baffle light and direct light together (Lambertian tube): the adjoint, which leaves every path
// with a lens-surface scatter to its forward pass, agrees with the forward estimator; one thread
// gives the same numbers as two.
TEST(SurfaceScatter, ForwardAndAdjointAgreeWithBaffleLightThroughAScatteringSinglet) {
  const SingletRig rig("roughness:20,1,0.05+cl:600", "lambertian:0.3");
  const std::vector<SourceDirection> dirs{{deg_to_rad(6.0), 0.0}, {deg_to_rad(20.0), 0.0}};
  PstOptions options;
  options.paths_per_angle = 600'000;
  options.max_order = 3;
  const PstCurve fwd = compute_pst(rig.problem, dirs, PstMethod::forward, options);
  const PstCurve adj = compute_pst(rig.problem, dirs, PstMethod::adjoint, options);
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const PstPoint &a = fwd.points[i], &b = adj.points[i];
    if (std::getenv("STRAY_DEBUG_LENS"))
      for (const PstPoint* p : {&a, &b})
        std::printf("th %g pst %.4g +- %.3g mech %.3g %.3g %.3g %.3g surfaces %.3g\n", p->theta_deg, p->pst.mean,
                    p->pst.std_error, p->by_mechanism[0], p->by_mechanism[1], p->by_mechanism[2], p->by_mechanism[3],
                    rig.surface_share(*p));
    EXPECT_GT(rig.surface_share(a), 0.05 * a.pst.mean) << i;
    EXPECT_LT(a.pst.std_error, 0.08 * a.pst.mean) << i;  // the wall light's heavy BSDF-sampled tail
    EXPECT_NEAR(a.pst.mean, b.pst.mean, 3 * std::hypot(a.pst.std_error, b.pst.std_error)) << i;
    expect_balanced(a);
    expect_balanced(b);
    EXPECT_LT(std::abs(a.energy.imbalance()), 1e-9 * a.energy.injected);
  }
  PstCurve one_fwd, one_adj;
  tbb::task_arena(1).execute([&] {
    one_fwd = compute_pst(rig.problem, dirs, PstMethod::forward, options);
    one_adj = compute_pst(rig.problem, dirs, PstMethod::adjoint, options);
  });
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    EXPECT_EQ(one_fwd.points[i].pst.mean, fwd.points[i].pst.mean);
    EXPECT_EQ(one_adj.points[i].pst.mean, adj.points[i].pst.mean);
  }
}

}  // namespace
}  // namespace stray::raytrace
