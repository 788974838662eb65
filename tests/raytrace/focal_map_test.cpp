// Focal-plane maps of the forward estimator (raytrace/focal_map.h, issue 7).
//  - Calibration: a path of score s carries s·A_map/N W (E_in = 1 W/m²) and adds s·A_map/(N·A_px)
//    W/m² to its pixel, so Σ E·A_px = mean score·A_map = PST·A_map = direct + scattered power, to
//    rounding (1e-12 relative). Checked on a Lambertian tube (direct + NEE/MIS scatter).
//  - The map's PST equals estimate_forward's on the map-rectangle receiver bit for bit (same
//    paths, same Rng streams), and the map is bit-identical for 1 and 2 threads.
//  - Bare absorbing tube of radius R, length L at small θ: direct light only, every ray of travel
//    direction d = −(sinθ cosψ, sinθ sinψ, cosθ) lands at f·(d_x, d_y)/(−d_z) = −f·tanθ·(cosψ, sinψ),
//    so the power-weighted centroid of the map is that point to within half a pixel, and the
//    power is cosθ·A(R, R, L tanθ)·E_in (A the overlap of the entrance and exit circles).
//  - Mixture map (an extended source Σ_k w_k·δ(s − s_k), w_k in W/m²): the same calibration,
//    Σ E·A_px = mean score·A_map = landing power; its PST equals estimate_forward_mixture's on the
//    map-rectangle receiver bit for bit. Through the bare absorbing tube the direct power is
//    Σ_k w_k·cosθ_k·A(R, R, L tanθ_k) (each beam's collimated closed form, all spots inside the map),
//    within 3σ; each beam's light lands in the pixel holding −f·tanθ_k·(cosψ_k, sinψ_k).
#include "raytrace/focal_map.h"

#include <cmath>

#include <gtest/gtest.h>
#include <oneapi/tbb/task_arena.h>

#include "core/units.h"
#include "raytrace/forward_estimator.h"
#include "raytrace/material_map.h"
#include "raytrace/test_meshes.h"

namespace stray::raytrace {
namespace {

constexpr double kR = 0.028, kL = 0.1, kF = 0.1;

PstProblem problem_for(const Scene& scene, const std::string& material) {
  PstProblem p;
  p.scene = &scene;
  p.materials = assign_materials({parse_material_rule("*=" + material, "test")}, scene.part_names());
  p.receiver = Receiver::focal_plane(kR, kF, geometry::FocalMask::disk(0.001));  // mask replaced by the map
  return p;
}

TEST(FocalMap, IntegralEqualsTalliedPowerAndPstMatchesEstimator) {
  const Scene scene(test::mesh_of({test::tube_part("tube", kR, 0.0, kL, 64)}));
  const PstProblem problem = problem_for(scene, "lambertian:0.3");
  PstOptions options;
  options.paths_per_angle = 40'000;
  const SourceDirection dir{deg_to_rad(10.0), deg_to_rad(30.0)};
  FocalMapSpec spec;
  spec.cols = 64, spec.rows = 48, spec.width_m = 0.06, spec.height_m = 0.045;
  const FocalMapResult map = estimate_focal_map(problem, dir, options, spec);

  const double area = spec.width_m * spec.height_m;
  const double power = map.direct_power_w + map.scattered_power_w;
  EXPECT_GT(map.direct_power_w, 0.0);
  EXPECT_GT(map.scattered_power_w, 0.0);
  EXPECT_NEAR(map.integral_w(), power, 1e-12 * power);
  EXPECT_NEAR(map.integral_w(), map.pst.pst.mean * area, 1e-12 * power);
  EXPECT_NEAR(map.direct_power_w, map.pst.direct.mean * area, 1e-12 * power);

  PstProblem rect = problem;
  rect.receiver = Receiver::focal_plane(kR, kF, geometry::FocalMask::rectangle(spec.width_m / 2, spec.height_m / 2));
  const std::vector<SourceDirection> dirs{dir};
  const PstCurve curve = estimate_forward(rect, dirs, options, true);
  EXPECT_EQ(curve.points[0].pst.mean, map.pst.pst.mean);
  EXPECT_EQ(curve.points[0].pst.std_error, map.pst.pst.std_error);

  tbb::task_arena one(1);
  FocalMapResult serial;
  one.execute([&] { serial = estimate_focal_map(problem, dir, options, spec); });
  EXPECT_EQ(serial.irradiance_w_m2, map.irradiance_w_m2);
  EXPECT_EQ(serial.pst.pst.mean, map.pst.pst.mean);
}

TEST(FocalMap, BareTubeDirectSpotAtMinusFTanTheta) {
  const Scene scene(test::mesh_of({test::tube_part("tube", kR, 0.0, kL, 128)}));
  const PstProblem problem = problem_for(scene, "absorber");
  PstOptions options;
  options.paths_per_angle = 20'000;
  FocalMapSpec spec;
  spec.cols = spec.rows = 200;
  spec.width_m = spec.height_m = 0.02;
  const double px = spec.width_m / spec.cols;
  for (const auto& [theta_deg, psi_deg] : {std::pair{2.0, 0.0}, std::pair{3.0, 120.0}, std::pair{4.0, -60.0}}) {
    const SourceDirection dir{deg_to_rad(theta_deg), deg_to_rad(psi_deg)};
    const FocalMapResult map = estimate_focal_map(problem, dir, options, spec);
    EXPECT_EQ(map.scattered_power_w, 0.0);
    double sx = 0, sy = 0, sw = 0;
    for (int row = 0; row < spec.rows; ++row)
      for (int col = 0; col < spec.cols; ++col) {
        const double w = map.at(row, col) * map.pixel_area_m2();
        sx += w * (-spec.width_m / 2 + (col + 0.5) * px);
        sy += w * (spec.height_m / 2 - (row + 0.5) * px);
        sw += w;
      }
    const double t = dir.theta_rad;
    const double ex = -kF * std::tan(t) * std::cos(dir.psi_rad), ey = -kF * std::tan(t) * std::sin(dir.psi_rad);
    ASSERT_GT(sw, 0.0);
    EXPECT_NEAR(sx / sw, ex, 0.5 * px) << theta_deg;
    EXPECT_NEAR(sy / sw, ey, 0.5 * px) << theta_deg;
    const double exact_w = std::cos(t) * test::circle_overlap_m2(kR, kL * std::tan(t));
    EXPECT_NEAR(sw, exact_w, 3 * map.pst.pst.std_error * spec.width_m * spec.height_m + 1e-15) << theta_deg;
  }
}

TEST(FocalMap, MixtureIntegralEqualsTalliedPowerAndMatchesMixtureEstimator) {
  const Scene scene(test::mesh_of({test::tube_part("tube", kR, 0.0, kL, 64)}));
  const PstProblem problem = problem_for(scene, "lambertian:0.3");
  PstOptions options;
  options.paths_per_angle = 30'000;
  const std::vector<SourceDirection> dirs{{deg_to_rad(5.0), deg_to_rad(10.0)}, {deg_to_rad(20.0), deg_to_rad(200.0)},
                                          {deg_to_rad(40.0), deg_to_rad(90.0)}};
  const std::vector<double> weights{2.0, 5.0, 3.0};  // W/m²
  FocalMapSpec spec;
  spec.cols = 60, spec.rows = 50, spec.width_m = 0.05, spec.height_m = 0.04;
  const FocalMapResult map = estimate_focal_map_mixture(problem, dirs, weights, options, spec);
  const double area = spec.width_m * spec.height_m;
  const double power = map.direct_power_w + map.scattered_power_w;
  EXPECT_GT(map.direct_power_w, 0.0);
  EXPECT_GT(map.scattered_power_w, 0.0);
  EXPECT_NEAR(map.integral_w(), power, 1e-12 * power);
  EXPECT_NEAR(map.integral_w(), map.pst.pst.mean * area, 1e-12 * power);

  PstProblem rect = problem;
  rect.receiver = Receiver::focal_plane(kR, kF, geometry::FocalMask::rectangle(spec.width_m / 2, spec.height_m / 2));
  const PstPoint p = estimate_forward_mixture(rect, dirs, weights, options);
  EXPECT_EQ(p.pst.mean, map.pst.pst.mean);
  EXPECT_EQ(p.pst.std_error, map.pst.pst.std_error);
  EXPECT_EQ(p.direct.mean, map.pst.direct.mean);

  tbb::task_arena one(1);
  FocalMapResult serial;
  one.execute([&] { serial = estimate_focal_map_mixture(problem, dirs, weights, options, spec); });
  EXPECT_EQ(serial.irradiance_w_m2, map.irradiance_w_m2);
}

TEST(FocalMap, MixtureThroughBareTubeGivesSumOfDirectClosedForms) {
  const Scene scene(test::mesh_of({test::tube_part("tube", kR, 0.0, kL, 128)}));
  const PstProblem problem = problem_for(scene, "absorber");
  PstOptions options;
  options.paths_per_angle = 60'000;
  const std::vector<SourceDirection> dirs{{deg_to_rad(1.0), deg_to_rad(0.0)}, {deg_to_rad(4.0), deg_to_rad(120.0)},
                                          {deg_to_rad(8.0), deg_to_rad(-60.0)}};
  const std::vector<double> weights{1.0, 4.0, 2.5};  // W/m²
  FocalMapSpec spec;
  spec.cols = spec.rows = 100;
  spec.width_m = spec.height_m = 0.04;
  const FocalMapResult map = estimate_focal_map_mixture(problem, dirs, weights, options, spec);
  EXPECT_EQ(map.scattered_power_w, 0.0);
  double exact_w = 0;
  const double px = spec.width_m / spec.cols;
  std::vector<std::pair<int, int>> spot_pixels;
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    const double t = dirs[k].theta_rad;
    exact_w += weights[k] * std::cos(t) * test::circle_overlap_m2(kR, kL * std::tan(t));
    const double x = -kF * std::tan(t) * std::cos(dirs[k].psi_rad), y = -kF * std::tan(t) * std::sin(dirs[k].psi_rad);
    spot_pixels.emplace_back(static_cast<int>(std::floor((spec.height_m / 2 - y) / px)),
                             static_cast<int>(std::floor((x + spec.width_m / 2) / px)));
  }
  const double sigma_w = map.pst.pst.std_error * spec.width_m * spec.height_m;
  EXPECT_NEAR(map.direct_power_w, exact_w, 3 * sigma_w);
  EXPECT_LT(sigma_w, 0.02 * exact_w);
  // All the light sits in the three spot pixels.
  double in_spots = 0;
  for (const auto& [row, col] : spot_pixels) in_spots += map.at(row, col) * map.pixel_area_m2();
  EXPECT_NEAR(in_spots, map.integral_w(), 1e-9 * map.integral_w());
}

}  // namespace
}  // namespace stray::raytrace
