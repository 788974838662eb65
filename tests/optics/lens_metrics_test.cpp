// Image-quality figures from the real-ray trace (optics/lens_metrics.h) against theory:
//  - a plano-convex N-BK7 singlet (curved side first) has under-corrected spherical aberration:
//    the marginal rays cross the axis in front of the paraxial focus, so the best-focus plane lies
//    towards the lens (shift < 0), its RMS spot is smaller than at the paraxial focus, and, with a
//    small pupil where third order dominates, the best-RMS plane is 2/3 of the way from the
//    paraxial to the marginal focus (transverse error 4Aρ³ + 2Bρ: minimum RMS at B = −4A/3, marginal
//    focus at B = −2A); the closed-form minimum is the minimum of RMS over a scan of planes;
//  - a thin lens with the stop on it passes the chief ray undeviated: distortion ≈ 0 at a small
//    field, and the reported figure is (h_chief − f tan θ)/(f tan θ) with h_chief from a ray traced
//    here through the pupil centre;
//  - a stop-limited pupil on axis loses no ray (vignetting 0); off axis the beam walks across the
//    rear surface of the same semi-diameter and is clipped (vignetting > 0), more at a larger angle.
#include <gtest/gtest.h>

#include <cmath>

#include "optics/glass_catalog.h"
#include "optics/lens_metrics.h"
#include "optics/paraxial.h"
#include "tests/optics/test_files.h"
#include "optics/real_ray.h"

namespace stray::optics {
namespace {

using testing::make_surface;

// The CLI.md example: R 51.68 mm, 4 mm of N-BK7, semi-diameter 12.7 mm, plane rear, 97 mm to the image.
Prescription plano_convex() {
  Prescription p;
  p.surfaces.push_back(make_surface(0.05168, 0.004, material_from_name("N-BK7", GlassCatalog::standard()), 0.0127));
  p.surfaces.push_back(make_surface(INFINITY, 0.097, Material::air(), 0.0127));
  return p;
}

constexpr double kWavelength = 550e-9;

TEST(LensMetrics, BestFocusOfSphericalAberrationIsTwoThirdsToTheMarginalFocus) {
  Prescription p = plano_convex();
  p.entrance_pupil_diameter_m = 0.008;  // f/12.5: third-order spherical aberration dominates
  const BestFocus focus = best_focus(p, kWavelength);
  EXPECT_LT(focus.rms_radius_m, focus.paraxial_rms_radius_m);
  EXPECT_LT(focus.shift_m, 0.0);  // under-corrected: towards the lens
  // The marginal focus: where the edge ray of the pupil crosses the axis, from the paraxial image plane.
  const ParaxialResult paraxial = analyse_paraxial(p, kWavelength);
  const Eigen::Vector3d d(0.0, 0.0, 1.0);
  const RealRayResult edge = trace_real_ray(
      p, kWavelength, collimated_ray_origin(p, 0.0, 0.0, 0.004, paraxial.entrance_pupil_z_m), d, paraxial.paraxial_image_z_m);
  ASSERT_EQ(edge.fate, RayFate::arrived);
  const double marginal_focus_shift = -edge.position_m.y() / (edge.direction.y() / edge.direction.z());
  EXPECT_LT(marginal_focus_shift, 0.0);
  EXPECT_NEAR(focus.shift_m / marginal_focus_shift, 2.0 / 3.0, 0.03);
  // The closed-form minimum is the minimum of a scan of planes (each spot recomputed from rays).
  const PupilRays bundle = trace_pupil_rays(p, kWavelength, 0.0, 32);
  auto rms_at = [&](double shift) {
    double w = 0, sx = 0, sy = 0, s2 = 0;
    std::vector<std::tuple<double, double, double>> hits;
    for (const PupilRay& r : bundle.rays) {
      if (r.ray.fate != RayFate::arrived) continue;
      const double x = r.ray.position_m.x() + shift * r.ray.direction.x() / r.ray.direction.z();
      const double y = r.ray.position_m.y() + shift * r.ray.direction.y() / r.ray.direction.z();
      hits.emplace_back(r.weight, x, y);
      w += r.weight, sx += r.weight * x, sy += r.weight * y;
    }
    for (const auto& [hw, x, y] : hits) s2 += hw * ((x - sx / w) * (x - sx / w) + (y - sy / w) * (y - sy / w));
    return std::sqrt(s2 / w);
  };
  EXPECT_NEAR(rms_at(0.0), focus.paraxial_rms_radius_m, 1e-12);
  EXPECT_NEAR(rms_at(focus.shift_m), focus.rms_radius_m, 1e-12);
  for (double ds : {-2e-4, -5e-5, 5e-5, 2e-4}) EXPECT_GT(rms_at(focus.shift_m + ds), focus.rms_radius_m);
}

TEST(LensMetrics, BestFocusAtFullApertureBeatsTheParaxialFocus) {
  const BestFocus focus = best_focus(plano_convex(), kWavelength);
  EXPECT_LT(focus.rms_radius_m, 0.5 * focus.paraxial_rms_radius_m);
  EXPECT_LT(focus.shift_m, 0.0);
}

TEST(LensMetrics, ThinLensWithStopOnItHasNoDistortion) {
  Prescription p;
  const Material bk7 = material_from_name("N-BK7", GlassCatalog::standard());
  p.surfaces.push_back(make_surface(0.2, 0.0005, bk7, 0.005));
  p.surfaces.push_back(make_surface(-0.2, 0.19, Material::air(), 0.005));
  const ParaxialResult paraxial = analyse_paraxial(p, kWavelength);
  for (double deg : {0.5, 1.0, 2.0}) {
    const double theta = deg * M_PI / 180.0;
    const FieldPoint f = field_point(p, kWavelength, theta);
    EXPECT_NEAR(f.paraxial_height_m, paraxial.efl_m * std::tan(theta), 1e-15);
    EXPECT_LT(std::abs(f.distortion), 1e-4) << deg;
    // The definition, with the chief ray traced here.
    const Eigen::Vector3d d(0.0, std::sin(theta), std::cos(theta));
    const RealRayResult chief = trace_real_ray(p, kWavelength, collimated_ray_origin(p, theta, 0.0, 0.0, 0.0), d,
                                               paraxial.paraxial_image_z_m);
    ASSERT_EQ(chief.fate, RayFate::arrived);
    const double ft = paraxial.efl_m * std::tan(theta);
    EXPECT_NEAR(f.chief_ray_height_m, chief.position_m.y(), 1e-15);
    EXPECT_NEAR(f.distortion, (chief.position_m.y() - ft) / ft, 1e-12);
  }
  EXPECT_EQ(field_point(p, kWavelength, 0.0).distortion, 0.0);
}

TEST(LensMetrics, VignettingIsZeroOnAxisAndGrowsWhereTheRearSurfaceClips) {
  const Prescription p = plano_convex();  // stop: the front surface, its semi-diameter sets the pupil
  EXPECT_EQ(vignetted_fraction(p, kWavelength, 0.0), 0.0);
  const double at5 = vignetted_fraction(p, kWavelength, 5.0 * M_PI / 180.0);
  const double at15 = vignetted_fraction(p, kWavelength, 15.0 * M_PI / 180.0);
  EXPECT_GT(at5, 0.0);
  EXPECT_GT(at15, at5);
  EXPECT_LT(at15, 1.0);
  // The same as the spot's transmitted fraction.
  EXPECT_NEAR(at15, 1.0 - real_ray_spot_rms(p, kWavelength, 15.0 * M_PI / 180.0).transmitted_fraction, 1e-12);
}

}  // namespace
}  // namespace stray::optics
