// Direct ray-traced Earth against the PST convolution (docs/model.md §2, "Per off-axis angle and
// through the baffle"). Each sunlit visible Earth cell k is a collimated source at s_k = (θ_k, ψ_k)
// carrying its normal irradiance E_n,k = L cos θ_e dA / r_s², so the irradiance at the baffle exit is
//     E_exit = Σ_k E_n,k · PST_exit(s_k)
// (PST per unit normal irradiance, docs/model.md §1). Two independent estimates of it:
//  (a) the binned spectrum E_n(θ) (0.25° bins) convolved with a forward PST curve sampled every 1°
//      in θ at ψ = 0 (log-linear interpolation, bin centres; albedo/pst_table.h; the vaned baffle
//      is taken as axially symmetric), 1σ from the independent per-angle errors;
//  (b) one forward mixture trace that samples cells in proportion to E_n,k and traces each path
//      from that cell's direction through the meshed baffle (albedo/earth_source.h), 1σ of the mean.
// They must agree within 3 combined σ plus an interpolation allowance for (a): log-linear
// interpolation on a grid of step h errs as O(h²), so with C_h and C_2h the convolutions on the 1°
// grid and on its every-other-point 2° subset, the step-h error is ≈ (C_h − C_2h)/3 (Richardson);
// the allowance is |C_h − C_2h|/3.
// Reference case: default vaned baffle, every part Lambertian 4 %, exit receiver; R = 6378.3 km,
// H = 500 km, φ = 22.5°, Sun at (θ, Φ) = (0°, 20°), uniform ρ = 0.3. The Earth spans θ ≈ 44.5°–90°
// (limb at 112.5° − asin(R/(R+H)) from the boresight), so all light is scattered.
// Also: the mixture of one direction with weight w equals w × the plain forward PST estimate's
// physics (same mean within 3σ), and the mixture result is bit-identical for 1 and 2 threads.
#include "albedo/earth_source.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include <cstdlib>

#include <gtest/gtest.h>
#include <oneapi/tbb/task_arena.h>

#include "albedo/pst_table.h"
#include "core/units.h"
#include "geometry/baffle_builder.h"
#include "raytrace/forward_estimator.h"
#include "raytrace/material_map.h"

namespace stray::albedo {
namespace {

struct BaffleProblem {
  geometry::BaffleDesign design;
  raytrace::Scene scene;
  raytrace::PstProblem problem;
  BaffleProblem()
      : design(geometry::build_baffle(geometry::baffle_spec(geometry::BafflePreset::vaned, {}))), scene(design.mesh) {
    problem.scene = &scene;
    problem.materials =
        raytrace::assign_materials({raytrace::parse_material_rule("*=lambertian:0.04", "test")}, scene.part_names());
    problem.receiver = raytrace::Receiver::exit_aperture(design.spec.exit_radius_m);
  }
};

PstTable curve_from(const raytrace::PstCurve& c, std::size_t stride) {
  std::vector<PstSample> samples;
  for (std::size_t i = 0; i < c.points.size(); i += stride) {
    const auto& p = c.points[i];
    samples.push_back({deg_to_rad(p.theta_deg), deg_to_rad(p.psi_deg), p.pst.mean, p.pst.std_error});
  }
  return PstTable(std::move(samples), "forward");
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Under the ASan+UBSan CI build (STRAY_SANITIZED=1, scripts/ci_sanitize.sh) the two traces use
// 10× fewer paths: the same assertions, with σ about 3× larger (still < 10 % of the values).
std::uint64_t sanitized_paths(std::uint64_t paths) { return std::getenv("STRAY_SANITIZED") ? paths / 10 : paths; }

TEST(EarthSource, DirectTraceAgreesWithPstConvolution) {
  const BaffleProblem b;
  const AlbedoScene scene = orbit_frame_scene(kEarthRadiusM, 500e3, deg_to_rad(22.5), 0.0, deg_to_rad(20.0), {});
  const ReflectanceGrid grid = ReflectanceGrid::constant(0.3);
  IntegrationOptions io;
  io.spectrum = true;
  const AlbedoResult albedo = entrance_irradiance(scene, grid, io);
  ASSERT_GT(albedo.normal_irradiance_w_m2, 0.0);

  // The cells' E_n shares add up to the integral's E_n (same quadrature).
  const EarthSource source = earth_source(sunlit_visible_cells(scene, grid, io));
  ASSERT_FALSE(source.directions.empty());
  EXPECT_NEAR(source.total_normal_irradiance_w_m2, albedo.normal_irradiance_w_m2, 1e-9 * albedo.normal_irradiance_w_m2);

  // (a) forward PST curve on a 1° grid covering the Earth's θ range, convolved.
  // The grid ends at 90° and starts at or below the smallest θ with an even number of steps, so
  // the 2° subset (every other point) spans the same range.
  constexpr double kStepDeg = 1.0;
  int steps = static_cast<int>(std::ceil((90.0 - rad_to_deg(albedo.min_off_axis_rad)) / kStepDeg - 1e-9));
  steps += steps % 2;
  std::vector<raytrace::SourceDirection> dirs;
  for (int i = 0; i <= steps; ++i) dirs.push_back({deg_to_rad(90.0 - kStepDeg * (steps - i)), 0.0});
  raytrace::PstOptions po;
  po.paths_per_angle = sanitized_paths(500'000);
  po.seed = 7;
  auto t0 = std::chrono::steady_clock::now();
  const raytrace::PstCurve pst = raytrace::compute_pst(b.problem, dirs, raytrace::PstMethod::forward, po);
  const double t_curve = seconds_since(t0);
  const PstConvolution fine = convolve(albedo.spectrum, curve_from(pst, 1));
  const PstConvolution coarse = convolve(albedo.spectrum, curve_from(pst, 2));
  EXPECT_EQ(fine.normal_outside_range_w_m2, 0.0);
  const double interpolation_allowance = std::abs(coarse.irradiance_w_m2 - fine.irradiance_w_m2) / 3.0;

  // (b) the direct mixture trace.
  raytrace::PstOptions mo = po;
  mo.paths_per_angle = sanitized_paths(10'000'000);
  mo.seed = 11;
  t0 = std::chrono::steady_clock::now();
  const EarthTraceResult direct = trace_earth(scene, grid, io, b.problem, mo);
  const double t_direct = seconds_since(t0);
  EXPECT_EQ(direct.cells, source.directions.size());
  EXPECT_EQ(direct.direct_w_m2, 0.0);

  const double sigma = std::hypot(fine.error_w_m2, direct.error_w_m2);
  std::printf("E_n = %.6g W/m2 over %zu cells, theta >= %.3f deg\n", albedo.normal_irradiance_w_m2, direct.cells,
              rad_to_deg(albedo.min_off_axis_rad));
  std::printf("(a) convolution E_exit = %.6g +- %.3g W/m2 (2 deg subset %.6g; allowance %.3g) in %.2f s\n",
              fine.irradiance_w_m2, fine.error_w_m2, coarse.irradiance_w_m2, interpolation_allowance, t_curve);
  std::printf("(b) direct trace  E_exit = %.6g +- %.3g W/m2 in %.2f s\n", direct.irradiance_w_m2, direct.error_w_m2,
              t_direct);
  ASSERT_GT(direct.irradiance_w_m2, 0.0);
  ASSERT_GT(fine.irradiance_w_m2, 0.0);
  EXPECT_LT(direct.error_w_m2, 0.1 * direct.irradiance_w_m2);  // the test resolves something
  EXPECT_LT(fine.error_w_m2, 0.1 * fine.irradiance_w_m2);
  EXPECT_NEAR(direct.irradiance_w_m2, fine.irradiance_w_m2, 3 * sigma + interpolation_allowance);
}

TEST(EarthSource, SingleDirectionMixtureMatchesForwardAndIsThreadIndependent) {
  const BaffleProblem b;
  const std::vector<raytrace::SourceDirection> dirs{{deg_to_rad(50.0), deg_to_rad(30.0)}};
  raytrace::PstOptions o;
  o.paths_per_angle = 60'000;
  const double w = 2.5;
  const std::vector<double> weights{w};
  const raytrace::PstPoint plain = raytrace::compute_pst(b.problem, dirs, raytrace::PstMethod::forward, o).points[0];
  raytrace::PstPoint one, two;
  tbb::task_arena(1).execute([&] { one = raytrace::estimate_forward_mixture(b.problem, dirs, weights, o); });
  tbb::task_arena(2).execute([&] { two = raytrace::estimate_forward_mixture(b.problem, dirs, weights, o); });
  EXPECT_EQ(one.pst.mean, two.pst.mean);
  EXPECT_EQ(one.pst.std_error, two.pst.std_error);
  ASSERT_GT(plain.pst.mean, 0.0);
  EXPECT_NEAR(one.pst.mean / w, plain.pst.mean, 3 * std::hypot(one.pst.std_error / w, plain.pst.std_error));
}

}  // namespace
}  // namespace stray::albedo
