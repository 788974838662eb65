// Numerical edge cases of the tracer (issue 9).
//  - Watertightness: a closed 12-gon prism (walls and fan caps sharing their vertices, one part).
//    A ray from inside aimed exactly at a shared vertex, the midpoint of a shared edge or any point
//    along a shared edge must hit the surface no farther than that point (plus the float
//    tolerance of the vertices, 1e-6 of the extent): otherwise it slipped between the triangles
//    (RTC_SCENE_FLAG_ROBUST is what guarantees this). Same from outside for every ray that enters
//    the solid at its target (rays merely touching a silhouette edge may pass). Leaks: must be 0.
//  - Grazing a vane: rays parallel to the axis through the shared (radial and diagonal) edges of a
//    vane annulus hit the vane at its plane.
//  - Source on axis (θ = 0): an absorbing tube of radius R with one absorbing vane of inner apothem
//    a: the beam passes only through the vane's hole, a 64-gon of area n a² tan(π/n), so
//    PST_exit = n a² tan(π/n)/(πR²) (exit disk of radius R), forward and adjoint within 3σ.
//  - Source at θ = 90°: no light crosses the entrance plane (cos θ = 0) and the outer walls only
//    scatter back outwards (two-sided surfaces reflect on the side the light came from), so
//    PST = 0 exactly for absorbing and Lambertian walls, forward and adjoint, no NaN.
//  - A one-triangle mesh (no crash, sensible PST): an absorbing triangle covering the whole exit
//    disk puts it in its shadow at θ = 0 (PST = 0 exactly); at θ = 60° the shadow has moved by
//    h tan θ and the PST is finite, ≥ 0 and at most the unobstructed cos θ (within 3σ).
#include <cmath>

#include <gtest/gtest.h>

#include "core/units.h"
#include "raytrace/material_map.h"
#include "raytrace/pst_problem.h"
#include "raytrace/scene.h"
#include "raytrace/test_meshes.h"

namespace stray::raytrace {
namespace {

constexpr double kR = 0.028, kL = 0.1;

// Closed prism: 12 wall quads between z = 0 and z = h, caps as fans around centre vertices.
geometry::Part closed_prism(double radius_m, double h_m, int n) {
  geometry::Part p;
  p.name = "can";
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    p.vertices_m.emplace_back(radius_m * std::cos(a), radius_m * std::sin(a), 0.0);
    p.vertices_m.emplace_back(radius_m * std::cos(a), radius_m * std::sin(a), h_m);
  }
  const auto bottom = static_cast<std::uint32_t>(p.vertices_m.size());
  p.vertices_m.emplace_back(0.0, 0.0, 0.0);
  p.vertices_m.emplace_back(0.0, 0.0, h_m);
  const std::uint32_t top = bottom + 1;
  for (int i = 0; i < n; ++i) {
    const auto b0 = static_cast<std::uint32_t>(2 * i), t0 = b0 + 1;
    const auto b1 = static_cast<std::uint32_t>(2 * ((i + 1) % n)), t1 = b1 + 1;
    p.triangles.push_back({b0, b1, t1});
    p.triangles.push_back({b0, t1, t0});
    p.triangles.push_back({bottom, b1, b0});
    p.triangles.push_back({top, t0, t1});
  }
  return p;
}

// Strictly inside closed_prism(radius, h, n) by more than `margin_m`.
bool inside_prism(const Eigen::Vector3d& p, double radius_m, double h_m, int n, double margin_m) {
  if (p.z() <= margin_m || p.z() >= h_m - margin_m) return false;
  const double apothem = radius_m * std::cos(kPi / n);
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * (i + 0.5) / n;  // outward normal of wall i
    if (p.x() * std::cos(a) + p.y() * std::sin(a) >= apothem - margin_m) return false;
  }
  return true;
}

// Points on every triangle edge (vertices, midpoints and seven interior fractions).
std::vector<Eigen::Vector3d> edge_targets(const geometry::Part& p) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& t : p.triangles)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = p.vertices_m[t[k]], b = p.vertices_m[t[(k + 1) % 3]];
      for (double f : {0.0, 0.5, 0.1, 0.2, 1.0 / 3.0, 0.4, 0.6, 0.7, 0.9}) out.push_back(a + f * (b - a));
    }
  return out;
}

TEST(TracerEdgeCases, ClosedPrismLeaksNothingThroughSharedEdgesAndVertices) {
  const geometry::Part can = closed_prism(0.03, 0.1, 12);
  const Scene scene(test::mesh_of({can}));
  const double tol = 1e-6 * 0.11;
  const std::vector<Eigen::Vector3d> origins = {
      {0, 0, 0.05}, {0.01, 0.005, 0.02}, {-0.02, 0.01, 0.09}, {0.0, 0.0, 0.0001},    // inside
      {0.2, 0.1, 0.05}, {0.0, 0.0, 0.4}, {-0.1, -0.2, -0.3}, {0.05, 0.0, 0.05}};  // outside
  std::size_t rays = 0, leaks = 0, unblocked = 0;
  for (const auto& o : origins)
    for (const auto& target : edge_targets(can)) {
      const Eigen::Vector3d d = target - o;
      const double dist = d.norm();
      if (dist < 1e-9) continue;
      Ray ray{o, d / dist};
      // From outside, only rays that enter the solid at the target count (the point just beyond
      // it is inside); a ray touching a silhouette edge may pass or hit, both are right.
      if (!inside_prism(o, 0.03, 0.1, 12, 0.0) && !inside_prism(target + 1e-4 * ray.direction, 0.03, 0.1, 12, 1e-6))
        continue;
      ++rays;
      const Hit hit = scene.intersect(ray);
      if (!hit.valid() || hit.distance_m > dist + tol) {
        ++leaks;
        ADD_FAILURE() << "leak from (" << o.transpose() << ") to (" << target.transpose() << ") valid " << hit.valid()
                      << " d " << hit.distance_m << " vs " << dist;
      }
      ray.tfar_m = dist + tol;
      if (!scene.occluded(ray)) ++unblocked;
    }
  EXPECT_GT(rays, 5000u);
  EXPECT_EQ(leaks, 0u) << "of " << rays << " rays";
  EXPECT_EQ(unblocked, 0u) << "of " << rays << " rays";
}

TEST(TracerEdgeCases, RaysGrazingVaneSharedEdgesHitTheVane) {
  const geometry::Part vane = test::annulus_part("vane", 0.02, kR, 0.05, 64, true);
  const Scene scene(test::mesh_of({vane}));
  std::size_t rays = 0, misses = 0;
  for (const auto& t : vane.triangles)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = vane.vertices_m[t[k]], b = vane.vertices_m[t[(k + 1) % 3]];
      // Skip the polygon's inner and outer boundary edges (both ends on the same circle): a ray
      // through a boundary edge may legitimately pass; shared edges join the two circles.
      if (std::abs(a.head<2>().norm() - b.head<2>().norm()) < 1e-9) continue;
      for (double f : {0.25, 0.5, 0.75}) {
        const Eigen::Vector3d p = a + f * (b - a);
        for (double sign : {1.0, -1.0}) {
          const Ray ray{Eigen::Vector3d(p.x(), p.y(), 0.05 - sign * 0.04), Eigen::Vector3d(0, 0, sign)};
          ++rays;
          const Hit hit = scene.intersect(ray);
          if (!hit.valid() || std::abs(hit.distance_m - 0.04) > 1e-7) ++misses;
        }
      }
    }
  EXPECT_GT(rays, 500u);
  EXPECT_EQ(misses, 0u) << "of " << rays;
}

PstProblem problem_for(const Scene& scene, const std::string& material) {
  PstProblem p;
  p.scene = &scene;
  p.materials = assign_materials({parse_material_rule("*=" + material, "test")}, scene.part_names());
  p.receiver = Receiver::exit_aperture(kR);
  return p;
}

TEST(TracerEdgeCases, SourceExactlyOnAxisThroughAVaneHole) {
  const double a = 0.02;
  const int n = 64;
  const Scene scene(test::mesh_of({test::tube_part("tube", kR, 0.0, kL, 64),
                                   test::annulus_part("vane", a, kR, 0.05, n, true)}));
  const PstProblem problem = problem_for(scene, "absorber");
  PstOptions options;
  options.paths_per_angle = 200'000;
  const std::vector<SourceDirection> axis = {{0.0, 0.0}};
  const double exact = n * a * a * std::tan(kPi / n) / (kPi * kR * kR);
  for (PstMethod m : {PstMethod::forward, PstMethod::adjoint}) {
    const PstPoint p = compute_pst(problem, axis, m, options).points.at(0);
    EXPECT_NEAR(p.pst.mean, exact, 3 * p.pst.std_error + 1e-12) << method_name(m);
    EXPECT_EQ(p.scattered.mean, 0.0) << method_name(m);
  }
}

TEST(TracerEdgeCases, SourceAtNinetyDegreesGivesExactZero) {
  const Scene scene(test::mesh_of({test::tube_part("tube", kR, 0.0, kL, 64),
                                   test::annulus_part("vane", 0.02, kR, 0.05, 64, true)}));
  PstOptions options;
  options.paths_per_angle = 50'000;
  const std::vector<SourceDirection> side = {{kPi / 2, 0.0}, {kPi / 2, deg_to_rad(33.0)}};
  for (const char* material : {"absorber", "lambertian:0.9"}) {
    const PstProblem problem = problem_for(scene, material);
    for (PstMethod m : {PstMethod::forward, PstMethod::adjoint}) {
      for (const PstPoint& p : compute_pst(problem, side, m, options).points) {
        EXPECT_EQ(p.pst.mean, 0.0) << material << " " << method_name(m) << " psi " << p.psi_deg;
        EXPECT_TRUE(std::isfinite(p.pst.std_error));
      }
    }
  }
}

TEST(TracerEdgeCases, OneTriangleMesh) {
  // Equilateral triangle centred on the axis at z = 0.05 with inradius 0.03 > R: covers the disk.
  geometry::Part tri;
  tri.name = "triangle";
  const double circum = 0.06;
  for (int k = 0; k < 3; ++k) {
    const double ang = kPi / 2 + 2 * kPi * k / 3;
    tri.vertices_m.emplace_back(circum * std::cos(ang), circum * std::sin(ang), 0.05);
  }
  tri.triangles.push_back({0, 1, 2});
  const Scene scene(test::mesh_of({tri}));
  const PstProblem problem = problem_for(scene, "absorber");
  PstOptions options;
  options.paths_per_angle = 50'000;
  const std::vector<SourceDirection> dirs = {{0.0, 0.0}, {deg_to_rad(60.0), 0.0}};
  for (PstMethod m : {PstMethod::forward, PstMethod::adjoint}) {
    const PstCurve c = compute_pst(problem, dirs, m, options);
    ASSERT_EQ(c.points.size(), 2u);
    EXPECT_EQ(c.points[0].pst.mean, 0.0) << method_name(m);
    for (const PstPoint& p : c.points) {
      EXPECT_TRUE(std::isfinite(p.pst.mean));
      EXPECT_GE(p.pst.mean, 0.0);
      EXPECT_LE(p.pst.mean - 3 * p.pst.std_error, std::cos(deg_to_rad(p.theta_deg)) + 1e-12);
    }
    EXPECT_GT(c.points[1].pst.mean, 0.0) << method_name(m);
  }
}

}  // namespace
}  // namespace stray::raytrace
