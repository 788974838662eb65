// Physics of the entrance-irradiance integral E_G = Σ L cos θ_a cos θ_e dA / r_s² (docs/model.md §2)
// against closed forms, plus the invariances of the geometry.
#include <gtest/gtest.h>

#include <cmath>

#include <oneapi/tbb/task_arena.h>

#include "albedo/albedo_scene.h"
#include "albedo/entrance_irradiance.h"
#include "albedo/synthetic_grid.h"
#include "core/units.h"

namespace stray::albedo {
namespace {

constexpr double kR = kEarthRadiusM;

AlbedoScene nadir_scene(double altitude_m, const Eigen::Vector3d& sun = Eigen::Vector3d(1, 0, 0)) {
  return vector_scene(Eigen::Vector3d(kR + altitude_m, 0, 0), sun, Eigen::Vector3d(-1, 0, 0));
}

// A map with longitude structure, so that misplacing it would change E.
ReflectanceGrid patterned_grid() {
  const std::size_t n_lat = 90, n_lon = 144;
  std::vector<double> v(n_lat * n_lon);
  for (std::size_t r = 0; r < n_lat; ++r)
    for (std::size_t c = 0; c < n_lon; ++c) {
      const double lat = deg_to_rad(-90.0 + 2.0 * (r + 0.5)), lon = deg_to_rad(-180.0 + 2.5 * (c + 0.5));
      v[r * n_lon + c] = 0.3 + 0.2 * std::sin(3 * lon) * std::cos(lat) + 0.1 * std::sin(2 * lat);
    }
  return ReflectanceGrid(n_lat, n_lon, std::move(v), {}, "pattern");
}

// Every visible cell radiating L onto a plate facing nadir: E = L ∫ cos θ_a dω over the Earth's
// disk, the projected solid angle of a cone of half-angle α (sin α = R/(R+H)): π sin²α. So
// E = π L (R/(R+H))².
TEST(EntranceIrradiance, UniformRadianceSphereOnNadirPlate) {
  for (double h : {500e3, 800e3, 36000e3}) {
    IntegrationOptions o;
    o.uniform_radiance_w_m2_sr = 100.0;
    const AlbedoResult r = entrance_irradiance(nadir_scene(h), ReflectanceGrid::constant(0.3), o);
    const double exact = kPi * 100.0 * std::pow(kR / (kR + h), 2);
    EXPECT_NEAR(r.entrance_irradiance_w_m2 / exact, 1.0, 1e-4) << "H = " << h;
  }
}

// Sun at the sub-satellite point, uniform ρ, nadir plate: every visible cell is sunlit and in front
// of the plate, and the integrand depends on the central angle c only. With D = R + H,
// r² = R² + D² − 2RD cos c, cos θ_e = (D cos c − R)/r, cos θ_a = (D − R cos c)/r, n_e·ŝ = cos c and
// dA = 2π R² sin c dc:
//   E = (ρ E_s/π) ∫ cos c cos θ_e cos θ_a / r² dA
//     = 2 ρ E_s R² ∫_{R/D}^{1} u (D u − R)(D − R u) / (R² + D² − 2 R D u)² du     (u = cos c),
// a smooth 1-D integral evaluated here by composite Simpson with 2·10⁵ intervals (error ≪ 1e-10).
TEST(EntranceIrradiance, FullySunlitNadirMatchesOneDimensionalIntegral) {
  const double rho = 0.3, es = kBandSolarIrradianceW_m2;
  for (double h : {500e3, 700e3}) {
    const double D = kR + h;
    auto f = [&](double u) {
      const double r2 = kR * kR + D * D - 2 * kR * D * u;
      return u * (D * u - kR) * (D - kR * u) / (r2 * r2);
    };
    const int n = 200000;
    const double a = kR / D, b = 1.0, step = (b - a) / n;
    double s = f(a) + f(b);
    for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * f(a + i * step);
    const double exact = 2 * rho * es * kR * kR * s * step / 3.0;
    const AlbedoResult r = entrance_irradiance(nadir_scene(h), ReflectanceGrid::constant(rho));
    EXPECT_NEAR(r.entrance_irradiance_w_m2 / exact, 1.0, 1e-4) << "H = " << h;
  }
}

// The cells of the integration grid tile their cap exactly: over the whole sphere (cap half-angle
// π) they sum to 4πR²; over the visible cap to 2πR²(1 − R/(R+H)) (zone area 2πR²(1 − cos c_max),
// cos c_max = R/(R+H)).
TEST(EntranceIrradiance, CellAreasTileSphereAndVisibleCap) {
  IntegrationOptions o;
  o.cap_half_angle_rad = kPi;
  const AlbedoResult whole = entrance_irradiance(nadir_scene(600e3), ReflectanceGrid::constant(0.3), o);
  EXPECT_NEAR(whole.cap_area_m2 / (4 * kPi * kR * kR), 1.0, 1e-9);
  for (double step_deg : {0.4, 0.2, 0.13}) {
    IntegrationOptions v;
    v.step_rad = deg_to_rad(step_deg);
    v.uniform_radiance_w_m2_sr = 1.0;
    const AlbedoResult cap = entrance_irradiance(nadir_scene(600e3), ReflectanceGrid::constant(0.3), v);
    const double exact = visible_cap_area_m2(kR, kR + 600e3);
    EXPECT_NEAR(exact, 2 * kPi * kR * kR * 600e3 / (kR + 600e3), exact * 1e-12);
    EXPECT_NEAR(cap.cap_area_m2 / exact, 1.0, 1e-9);
    // A nadir plate sees the whole cap (θ_a ≤ α < 90°): every cell contributes.
    EXPECT_NEAR(cap.contributing_area_m2 / exact, 1.0, 1e-9);
  }
}

// Rotating the whole configuration (satellite, Sun, boresight and the map with them) is a change
// of frame: E must not change. The integration grid is built from the satellite and boresight, so
// the sums agree to rounding.
TEST(EntranceIrradiance, RotatingEverythingChangesNothing) {
  const ReflectanceGrid grid = patterned_grid();
  MapPlacement place;
  place.subsatellite_lat_rad = deg_to_rad(35.0);
  place.subsatellite_lon_rad = deg_to_rad(-60.0);
  place.heading_rad = deg_to_rad(20.0);
  const AlbedoScene base = orbit_frame_scene(kR, 600e3, deg_to_rad(25.0), deg_to_rad(10.0), deg_to_rad(30.0), place);
  IntegrationOptions o;
  o.spectrum = true;
  o.psi_bins = 8;
  const AlbedoResult a = entrance_irradiance(base, grid, o);
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  const AlbedoResult b = entrance_irradiance(rotated(base, rot), grid, o);
  EXPECT_GT(a.entrance_irradiance_w_m2, 1.0);
  EXPECT_NEAR(b.entrance_irradiance_w_m2 / a.entrance_irradiance_w_m2, 1.0, 1e-9);
  EXPECT_NEAR(b.normal_irradiance_w_m2 / a.normal_irradiance_w_m2, 1.0, 1e-9);
  for (std::size_t k = 0; k < a.spectrum.normal_w_m2.size(); ++k)
    EXPECT_NEAR(a.spectrum.normal_w_m2[k], b.spectrum.normal_w_m2[k], 1e-9 * a.normal_irradiance_w_m2);
}

// The orbit-frame form with the map placed at a sub-satellite point and heading must equal the
// Earth-fixed vector form of the same configuration (satellite above that point, Sun and boresight
// rotated into the Earth-fixed frame): the map is placed correctly. A wrong placement (another
// sub-satellite longitude) must change E on a map with longitude structure.
TEST(EntranceIrradiance, EarthFixedMapPlacedBySubsatelliteAndSubsolarPoints) {
  const ReflectanceGrid grid = patterned_grid();
  MapPlacement place;
  place.subsatellite_lat_rad = deg_to_rad(-20.0);
  place.subsatellite_lon_rad = deg_to_rad(75.0);
  place.heading_rad = deg_to_rad(-40.0);
  const AlbedoScene orbit = orbit_frame_scene(kR, 700e3, deg_to_rad(30.0), deg_to_rad(15.0), deg_to_rad(20.0), place);
  const Eigen::Matrix3d& m = orbit.earth_from_frame;
  const AlbedoScene fixed = vector_scene(m * orbit.satellite_m, m * orbit.sun_dir, m * orbit.boresight);
  EXPECT_NEAR((fixed.satellite_m.normalized() -
               direction_of_lat_lon(place.subsatellite_lat_rad, place.subsatellite_lon_rad)).norm(), 0.0, 1e-12);
  const double ea = entrance_irradiance(orbit, grid).entrance_irradiance_w_m2;
  const double eb = entrance_irradiance(fixed, grid).entrance_irradiance_w_m2;
  EXPECT_NEAR(eb / ea, 1.0, 1e-9);
  MapPlacement moved = place;
  moved.subsatellite_lon_rad += deg_to_rad(30.0);
  const double ec = entrance_irradiance(
      orbit_frame_scene(kR, 700e3, deg_to_rad(30.0), deg_to_rad(15.0), deg_to_rad(20.0), moved), grid).entrance_irradiance_w_m2;
  EXPECT_GT(std::abs(ec / ea - 1.0), 1e-3);

  // Placement by the sub-solar point: X̂ lands on the sub-satellite point and ŝ on the sub-solar one.
  MapPlacement by_sun;
  by_sun.subsatellite_lat_rad = deg_to_rad(10.0);
  by_sun.subsatellite_lon_rad = deg_to_rad(20.0);
  const AlbedoScene tmp = orbit_frame_scene(kR, 700e3, deg_to_rad(30.0), deg_to_rad(15.0), deg_to_rad(20.0), place);
  const double central = std::acos(tmp.sun_dir.x());
  // A sub-solar point `central` away from the sub-satellite point, due north.
  by_sun.subsolar_lat_rad = by_sun.subsatellite_lat_rad + central;
  by_sun.subsolar_lon_rad = by_sun.subsatellite_lon_rad;
  const AlbedoScene s = orbit_frame_scene(kR, 700e3, deg_to_rad(30.0), deg_to_rad(15.0), deg_to_rad(20.0), by_sun);
  EXPECT_NEAR((s.earth_from_frame * Eigen::Vector3d(1, 0, 0) -
               direction_of_lat_lon(by_sun.subsatellite_lat_rad, by_sun.subsatellite_lon_rad)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s.earth_from_frame * s.sun_dir - direction_of_lat_lon(*by_sun.subsolar_lat_rad, *by_sun.subsolar_lon_rad)).norm(),
              0.0, 1e-12);
  EXPECT_NEAR((s.earth_from_frame * s.earth_from_frame.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
}

// The quadrature converges as O(step²) at worst (the Ω1/Ω3 edges are kinks, not jumps): against a
// 0.025° reference, the relative error of 0.4°, 0.2°, 0.1°, 0.05° stays below 1e-3·(step/0.4°)²,
// the coarsest is the worst and the finest the best.
TEST(EntranceIrradiance, RefiningTheStepConverges) {
  const AlbedoScene scene = orbit_frame_scene(kR, 500e3, deg_to_rad(22.5), 0.0, deg_to_rad(20.0), {});
  auto e = [&](double step) {
    IntegrationOptions o;
    o.step_rad = deg_to_rad(step);
    return entrance_irradiance(scene, ReflectanceGrid::constant(0.3), o).entrance_irradiance_w_m2;
  };
  const double ref = e(0.025);
  std::vector<double> err;
  for (double step : {0.4, 0.2, 0.1, 0.05}) {
    err.push_back(std::abs(e(step) / ref - 1.0));
    EXPECT_LT(err.back(), 1e-3 * std::pow(step / 0.4, 2)) << "step " << step;
  }
  EXPECT_GT(err[0], err[1]);
  EXPECT_GT(err[0], err[2]);
  EXPECT_LT(err[3], err[2]);
}

// Fixed row blocks added in order: the same bits for one thread and for all threads.
TEST(EntranceIrradiance, ResultDoesNotDependOnThreadCount) {
  const AlbedoScene scene = orbit_frame_scene(kR, 600e3, deg_to_rad(25.0), 0.0, deg_to_rad(20.0), {});
  IntegrationOptions o;
  o.spectrum = true;
  const ReflectanceGrid grid = synthetic_grid();
  AlbedoResult one;
  tbb::task_arena(1).execute([&] { one = entrance_irradiance(scene, grid, o); });
  const AlbedoResult all = entrance_irradiance(scene, grid, o);
  EXPECT_EQ(one.entrance_irradiance_w_m2, all.entrance_irradiance_w_m2);
  EXPECT_EQ(one.spectrum.normal_w_m2, all.spectrum.normal_w_m2);
}

// The spectrum is a partition of the same sum: its bins add up to E_G and E_n; the cell list of
// the ray-traced Earth source carries the same E_n.
TEST(EntranceIrradiance, SpectrumAndCellListAddUpToTotals) {
  const AlbedoScene scene = orbit_frame_scene(kR, 600e3, deg_to_rad(22.5), 0.0, deg_to_rad(20.0), {});
  IntegrationOptions o;
  o.spectrum = true;
  o.psi_bins = 12;
  const ReflectanceGrid grid = synthetic_grid();
  const AlbedoResult r = entrance_irradiance(scene, grid, o);
  double sg = 0, sn = 0;
  for (std::size_t k = 0; k < r.spectrum.normal_w_m2.size(); ++k) sg += r.spectrum.entrance_w_m2[k], sn += r.spectrum.normal_w_m2[k];
  EXPECT_NEAR(sg / r.entrance_irradiance_w_m2, 1.0, 1e-12);
  EXPECT_NEAR(sn / r.normal_irradiance_w_m2, 1.0, 1e-12);
  // Nothing in front of the Earth limb: θ ≥ φ + (90° − α) less one cell.
  const double limb = deg_to_rad(22.5) + std::acos(kR / (kR + 600e3));
  EXPECT_GT(r.min_off_axis_rad, limb - deg_to_rad(0.5));
  const auto cells = sunlit_visible_cells(scene, grid, o);
  double en = 0;
  for (const auto& c : cells) {
    en += c.normal_irradiance_w_m2;
    EXPECT_NEAR(c.position_m.norm(), kR, 1e-3);
    EXPECT_GT(c.normal.dot(scene.sun_dir), 0.0);
    EXPECT_GT(scene.boresight.dot(c.position_m - scene.satellite_m), 0.0);
  }
  EXPECT_EQ(cells.size(), r.contributing_cells);
  // Binning the cell list by hand gives the same spectrum.
  std::vector<double> by_hand(r.spectrum.normal_w_m2.size(), 0.0);
  for (const auto& c : cells)
    by_hand[r.spectrum.index(static_cast<int>(c.off_axis_rad / o.theta_bin_rad),
                             static_cast<int>(c.psi_rad / (2 * kPi) * o.psi_bins))] += c.normal_irradiance_w_m2;
  for (std::size_t k = 0; k < by_hand.size(); ++k) ASSERT_NEAR(by_hand[k], r.spectrum.normal_w_m2[k], 1e-12) << k;
  EXPECT_NEAR(en / r.normal_irradiance_w_m2, 1.0, 1e-12);
}

// The field cut keeps the cells within `fov` of the boresight: for a uniform-radiance Earth seen
// through a cone lying wholly on the Earth's disk (boresight 10° off nadir, fov 20° < α − 10°),
// E = L ∫_cone cos θ dω = π L sin² fov, whatever the tilt. The cut edge falls inside cells (a
// jump, error O(step) per edge cell, averaging out along the edge): checked to 2e-3 at 0.05°.
TEST(EntranceIrradiance, FieldCutGivesConeProjectedSolidAngle) {
  IntegrationOptions o;
  o.uniform_radiance_w_m2_sr = 1.0;
  o.fov_half_rad = deg_to_rad(20.0);
  o.step_rad = deg_to_rad(0.05);
  const double tilt = deg_to_rad(10.0);
  const AlbedoScene scene = vector_scene(Eigen::Vector3d(kR + 600e3, 0, 0), Eigen::Vector3d(1, 0, 0),
                                         Eigen::Vector3d(-std::cos(tilt), 0, std::sin(tilt)));
  const AlbedoResult r = entrance_irradiance(scene, ReflectanceGrid::constant(0.3), o);
  EXPECT_NEAR(r.entrance_irradiance_w_m2 / (kPi * std::pow(std::sin(deg_to_rad(20.0)), 2)), 1.0, 2e-3);
}

// The Sun seen from G: its off-axis angle, and whether the Earth is in the way.
TEST(SunView, OffAxisAngleAndEarthBlocking) {
  const AlbedoScene ref = orbit_frame_scene(kR, 500e3, deg_to_rad(22.5), 0.0, deg_to_rad(20.0), {});
  EXPECT_NEAR(rad_to_deg(sun_view(ref).off_axis_rad), 90.0 - 20.0 - 22.5, 1e-9);
  EXPECT_FALSE(sun_view(ref).blocked_by_earth);
  EXPECT_TRUE(sun_view(nadir_scene(500e3, Eigen::Vector3d(-1, 0, 0))).blocked_by_earth);
  EXPECT_FALSE(sun_view(nadir_scene(500e3, Eigen::Vector3d(0, 1, 0))).blocked_by_earth);
  // Just below the limb as seen from G (dip 90° − α below the horizontal) is blocked.
  const double dip = std::acos(kR / (kR + 500e3));
  const Eigen::Vector3d below(-std::sin(dip + 0.01), 0, std::cos(dip + 0.01));
  const Eigen::Vector3d above(-std::sin(dip - 0.01), 0, std::cos(dip - 0.01));
  EXPECT_TRUE(sun_view(nadir_scene(500e3, below)).blocked_by_earth);
  EXPECT_FALSE(sun_view(nadir_scene(500e3, above)).blocked_by_earth);
}

}  // namespace
}  // namespace stray::albedo
