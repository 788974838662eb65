// Embree scene against closed forms. A ray from the axis of a regular N-gon tube (walls tangent to
// the circle of radius R at their midlines) towards azimuth φ meets the facet whose midline lies at
// φ_m at the distance R/cos(φ − φ_m): Embree's hit must match it to 1e-5 relative, and name the
// part. A ray along the axis leaves through the open ends and hits nothing. Rays aimed exactly at
// edges and vertices shared by adjacent triangles of a closed box, or of a thin annular vane, must
// hit (the robust scene does not leak). Leaving a surface with the ray-offset policy never re-hits
// the same surface, yet a ray going into a 10 µm thick plate still finds its far face.
#include "raytrace/scene.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/random.h"
#include "raytrace/test_meshes.h"

namespace stray::raytrace {
namespace {

TEST(Scene, TubeHitDistanceMatchesPolygonClosedForm) {
  const double r = 0.028, length = 0.1;
  const int facets = 64;
  const Scene scene(test::mesh_of({test::annulus_part("lip", 0.028, 0.04, length, facets, true),
                                   test::tube_part("tube", r, 0.0, length, facets)}));
  ASSERT_EQ(scene.part_count(), 2u);
  Rng rng(7);
  for (int i = 0; i < 2000; ++i) {
    const double phi = 2 * kPi * rng.uniform();
    const double z = 0.005 + 0.09 * rng.uniform();
    Ray ray;
    ray.origin_m = Eigen::Vector3d(0, 0, z);
    ray.direction = Eigen::Vector3d(std::cos(phi), std::sin(phi), 0);
    const Hit hit = scene.intersect(ray);
    ASSERT_TRUE(hit.valid());
    EXPECT_EQ(scene.part_name(hit.part), "tube");
    // Facet k spans azimuths [2πk/N, 2π(k+1)/N]; its midline is at π(2k+1)/N.
    const double k = std::floor(phi / (2 * kPi / facets));
    const double phi_m = kPi * (2 * k + 1) / facets;
    const double expected = r / std::cos(phi - phi_m);
    EXPECT_NEAR(hit.distance_m, expected, 1e-5 * expected) << "phi " << phi;
    EXPECT_NEAR(hit.normal.norm(), 1.0, 1e-12);
    EXPECT_NEAR(std::abs(hit.normal.dot(Eigen::Vector3d(std::cos(phi_m), std::sin(phi_m), 0))), 1.0, 1e-9);
    EXPECT_EQ(scene.occluded(ray), true);
  }
}

TEST(Scene, RayThroughOpenEndsHitsNothing) {
  const Scene scene(test::mesh_of({test::tube_part("tube", 0.028, 0.0, 0.1, 64)}));
  for (double x : {0.0, 0.01, -0.02, 0.027}) {
    Ray ray;
    ray.origin_m = Eigen::Vector3d(x, 0, 0.5);
    ray.direction = Eigen::Vector3d(0, 0, -1);
    EXPECT_FALSE(scene.intersect(ray).valid()) << x;
    EXPECT_FALSE(scene.occluded(ray)) << x;
  }
}

TEST(Scene, GrazingSharedEdgesDoNotLeak) {
  // Closed box: rays from the centre towards every vertex and edge midpoint and along face
  // diagonals (the shared edges of the two triangles of each face).
  const Eigen::Vector3d lo(-0.01, -0.02, -0.03), hi(0.03, 0.02, 0.01);
  const Scene box(test::mesh_of({test::box_part("box", lo, hi)}));
  const geometry::Part part = test::box_part("box", lo, hi);
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  int rays = 0;
  auto shoot_at = [&](const Eigen::Vector3d& aim) {
    Ray ray;
    ray.origin_m = centre;
    ray.direction = (aim - centre).normalized();
    ++rays;
    EXPECT_TRUE(box.intersect(ray).valid()) << aim.transpose();
  };
  for (const auto& t : part.triangles)  // every triangle edge: the box edges and the face diagonals
    for (int e = 0; e < 3; ++e)
      for (double s = 0; s <= 1.0; s += 0.0625)
        shoot_at((1 - s) * part.vertices_m[t[e]] + s * part.vertices_m[t[(e + 1) % 3]]);
  EXPECT_GT(rays, 100);
  // Thin annular vane: rays straight down at the radial and diagonal edges of its triangles.
  const int facets = 48;
  const Scene vane(test::mesh_of({test::annulus_part("vane_1", 0.02, 0.03, 0.05, facets, true)}));
  const double k = 1.0 / std::cos(kPi / facets);
  for (int i = 0; i < facets; ++i) {
    const double a0 = 2 * kPi * i / facets, a1 = 2 * kPi * (i + 1) / facets;
    const Eigen::Vector3d in0(k * 0.02 * std::cos(a0), k * 0.02 * std::sin(a0), 0);
    const Eigen::Vector3d out0(k * 0.03 * std::cos(a0), k * 0.03 * std::sin(a0), 0);
    const Eigen::Vector3d out1(k * 0.03 * std::cos(a1), k * 0.03 * std::sin(a1), 0);
    for (double s = 0.05; s < 1.0; s += 0.1) {
      for (const Eigen::Vector3d& p : {Eigen::Vector3d(in0 + s * (out0 - in0)), Eigen::Vector3d(in0 + s * (out1 - in0))}) {
        Ray ray;
        ray.origin_m = Eigen::Vector3d(p.x(), p.y(), 0.1);
        ray.direction = Eigen::Vector3d(0, 0, -1);
        EXPECT_TRUE(vane.intersect(ray).valid()) << p.transpose();
      }
    }
  }
}

TEST(Scene, OffsetPolicyOnThinPlate) {
  // A 10 µm thick plate (box) in a 0.2 m scene.
  const Scene scene(test::mesh_of({test::box_part("vane", Eigen::Vector3d(-0.1, -0.1, 0.05),
                                                  Eigen::Vector3d(0.1, 0.1, 0.05 + 1e-5))}));
  EXPECT_LT(scene.offset_m(), 1e-6);
  Rng rng(3);
  for (int i = 0; i < 1000; ++i) {
    Ray ray;
    ray.origin_m = Eigen::Vector3d(0.16 * rng.uniform() - 0.08, 0.16 * rng.uniform() - 0.08, 0.2);
    const Eigen::Vector3d d(0.2 * rng.uniform() - 0.1, 0.2 * rng.uniform() - 0.1, -1);
    ray.direction = d.normalized();
    const Hit hit = scene.intersect(ray);
    ASSERT_TRUE(hit.valid());
    const Eigen::Vector3d p = ray.origin_m + hit.distance_m * ray.direction;
    EXPECT_NEAR(p.z(), 0.05 + 1e-5, 1e-9);
    // Reflect (leave on the incident side): no self-hit.
    const Eigen::Vector3d up(ray.direction.x(), ray.direction.y(), -ray.direction.z());
    Ray out{scene.leave_surface(p, hit.normal, up), up};
    EXPECT_FALSE(scene.intersect(out).valid());
    // Continue into the plate: the far face is found 10 µm below.
    Ray in{scene.leave_surface(p, hit.normal, ray.direction), ray.direction};
    const Hit far = scene.intersect(in);
    ASSERT_TRUE(far.valid());
    EXPECT_NEAR((in.origin_m + far.distance_m * in.direction).z(), 0.05, 1e-9);
  }
}

TEST(Scene, BatchedOcclusionMatchesSingleRays) {
  const Scene scene(test::mesh_of({test::tube_part("tube", 0.028, 0.0, 0.1, 32)}));
  Rng rng(11);
  std::vector<Ray> rays;
  for (int i = 0; i < 500; ++i) {
    Ray ray;
    ray.origin_m = Eigen::Vector3d(0.02 * rng.uniform() - 0.01, 0.02 * rng.uniform() - 0.01, 0.05);
    ray.direction = Eigen::Vector3d(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5).normalized();
    ray.tfar_m = 0.1 * rng.uniform();
    rays.push_back(ray);
  }
  std::vector<std::uint8_t> blocked(rays.size());
  scene.occluded_batch(rays, blocked);
  int n_blocked = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    EXPECT_EQ(blocked[i] != 0, scene.occluded(rays[i]));
    n_blocked += blocked[i];
  }
  EXPECT_GT(n_blocked, 50);
  EXPECT_LT(n_blocked, 450);
}

TEST(Scene, BadMeshIsInputError) {
  geometry::Part bad = test::box_part("box", Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  bad.triangles.push_back({0, 1, 99});
  EXPECT_THROW(Scene(test::mesh_of({bad})), InputError);
  EXPECT_THROW(Scene(geometry::Mesh{}), InputError);
}

}  // namespace
}  // namespace stray::raytrace
