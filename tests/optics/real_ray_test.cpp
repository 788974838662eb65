// Exact real rays (Snell's law in vector form) against closed forms:
//  - a concave spherical mirror of radius R: the ray at height h (sin θ = h/|R|) crosses the axis
//    |R|/(2 cos θ) from the centre of curvature, so at the paraxial focus it is
//    −(|R|/2)(1/cos θ − 1) tan 2θ off axis; a paraboloid (k = −1, or a plane with the even-asphere
//    term r²/(2R)) sends every ray through its focus;
//  - rays near the axis land on the paraxial focus, and the on-axis spot of a spherically aberrated
//    singlet grows as the cube of the aperture (third-order spherical aberration: RMS(a)/RMS(a/2) → 8);
//  - a ray entering a dense glass ball steeply meets the plane rear face beyond the critical angle
//    (total internal reflection) and is stopped there;
//  - Edmund 49-270's CLAP of 1.25 mm on its stop passes (2.5/3)² of its 3 mm pupil;
//  - a small-aperture beam at field angle θ images at EFL·tan θ.
#include <gtest/gtest.h>

#include <cmath>

#include "optics/paraxial.h"
#include "optics/real_ray.h"
#include "optics/zemax_reader.h"
#include "test_files.h"

namespace stray::optics {
namespace {
using namespace stray::optics::testing;

Prescription mirror(double radius_m, double conic) {
  Prescription p;
  Surface m;
  m.curvature_per_m = 1.0 / radius_m;
  m.conic = conic;
  m.thickness_m = radius_m / 2.0;  // back to the paraxial focus
  m.material = Material::mirror();
  m.semi_diameter_m = 0.05;
  p.surfaces = {m};
  return p;
}

TEST(RealRay, SphericalMirrorMatchesTheClosedForm) {
  const double radius = -0.2;  // concave towards the light, centre of curvature at z = −0.2 m
  const Prescription p = mirror(radius, 0.0);
  for (double h : {0.001, 0.01, 0.02, 0.04}) {
    const RealRayResult r = trace_real_ray(p, 550e-9, {0.0, h, -0.5}, {0.0, 0.0, 1.0}, radius / 2.0);
    ASSERT_EQ(r.fate, RayFate::arrived);
    const double theta = std::asin(h / std::abs(radius));
    const double expected = -(std::abs(radius) / 2.0) * (1.0 / std::cos(theta) - 1.0) * std::tan(2.0 * theta);
    EXPECT_NEAR(r.position_m.y(), expected, 1e-15) << h;
    EXPECT_NEAR(r.position_m.x(), 0.0, 1e-18);
    EXPECT_LT(r.direction.z(), 0.0);  // going back towards −z
  }
}

TEST(RealRay, ParaboloidFocusesEveryRay) {
  const Prescription p = mirror(-0.2, -1.0);
  for (double h : {0.001, 0.02, 0.045}) {
    const RealRayResult r = trace_real_ray(p, 550e-9, {0.0, h, -0.5}, {0.0, 0.0, 1.0}, -0.1);
    EXPECT_NEAR(r.position_m.y(), 0.0, 1e-15) << h;
  }
  // The same paraboloid written as a plane plus an even-asphere r² term z = r²/(2R): found by the
  // Newton iteration on the asphere, not by the conic's quadratic.
  Prescription asphere = p;
  asphere.surfaces[0].curvature_per_m = 0.0;
  asphere.surfaces[0].conic = 0.0;
  asphere.surfaces[0].aspheric = {1.0 / (2.0 * -0.2)};
  for (double h : {0.001, 0.02, 0.045}) {
    const RealRayResult r = trace_real_ray(asphere, 550e-9, {0.0, h, -0.5}, {0.0, 0.0, 1.0}, -0.1);
    ASSERT_EQ(r.fate, RayFate::arrived);
    EXPECT_NEAR(r.position_m.y(), 0.0, 1e-14) << h;
  }
  EXPECT_NEAR(analyse_paraxial(asphere, 550e-9).bfl_m, -0.1, 1e-15);
  Prescription with_pupil = p;
  with_pupil.entrance_pupil_diameter_m = 0.08;
  const SpotResult spot = real_ray_spot_rms(with_pupil, 550e-9);
  EXPECT_LT(spot.rms_radius_m, 1e-14);
  EXPECT_EQ(spot.arrived, spot.rays);
  EXPECT_NEAR(spot.transmitted_fraction, 1.0, 1e-12);
}

TEST(RealRay, SingletSpotGrowsAsTheCubeOfTheAperture) {
  Prescription p = read_zemax(lens_data("singlet_thorlabs_LA1131-A.zmx"));
  const double wavelength = p.primary_wavelength_m();
  const ParaxialResult r = analyse_paraxial(p, wavelength);
  // A ray 10 µm off axis lands on the paraxial focus (its aberration ∝ h³ is ~1e-14 m).
  const RealRayResult near_axis = trace_real_ray(p, wavelength, {0.0, 1e-5, -0.1}, {0.0, 0.0, 1.0}, r.paraxial_image_z_m);
  EXPECT_NEAR(near_axis.position_m.y(), 0.0, 1e-12);
  p.entrance_pupil_diameter_m = 2e-3;
  const double big = real_ray_spot_rms(p, wavelength).rms_radius_m;
  p.entrance_pupil_diameter_m = 1e-3;
  const double small = real_ray_spot_rms(p, wavelength).rms_radius_m;
  EXPECT_GT(small, 0.0);
  EXPECT_NEAR(big / small, 8.0, 0.08);
  // At the file's full 22.86 mm pupil (F/2.2) the spherical aberration is large.
  p.entrance_pupil_diameter_m = 22.86e-3;
  EXPECT_GT(real_ray_spot_rms(p, wavelength).rms_radius_m, 50e-6);
}

TEST(RealRay, TotalInternalReflectionStopsTheRay) {
  const GlassCatalog& catalog = GlassCatalog::standard();
  Prescription p;
  Surface front, back;
  front.curvature_per_m = 1.0 / 0.005;
  front.thickness_m = 0.005;
  front.material = material_from_name("N-SF6", catalog);
  front.semi_diameter_m = 0.005;
  back.thickness_m = 0.01;
  back.semi_diameter_m = 0.005;
  p.surfaces = {front, back};
  // At h = 4.8 mm the ray meets the 5 mm sphere at 73.7°, refracts to 32.1° from the normal and runs
  // 41.6° from the axis: beyond N-SF6's critical angle asin(1/1.805) = 33.6° at the plane face.
  const RealRayResult tir = trace_real_ray(p, 587.6e-9, {0.0, 0.0048, -0.1}, {0.0, 0.0, 1.0}, 0.02);
  EXPECT_EQ(tir.fate, RayFate::total_internal_reflection);
  EXPECT_EQ(tir.surface, 1u);
  const RealRayResult through = trace_real_ray(p, 587.6e-9, {0.0, 0.001, -0.1}, {0.0, 0.0, 1.0}, 0.02);
  EXPECT_EQ(through.fate, RayFate::arrived);
  p.entrance_pupil_diameter_m = 0.0099;
  const SpotResult spot = real_ray_spot_rms(p, 587.6e-9);
  EXPECT_GT(spot.total_internal_reflection, 0u);
  EXPECT_EQ(spot.arrived + spot.total_internal_reflection + spot.vignetted + spot.missed, spot.rays);
}

TEST(RealRay, ClearApertureVignettesThe49270Pupil) {
  const Prescription p = read_zemax(lens_data("doublet_edmund_49270_utf16.zmx"));
  const SpotResult spot = real_ray_spot_rms(p, p.primary_wavelength_m(), 0.0, 64);
  EXPECT_GT(spot.vignetted, 0u);
  EXPECT_NEAR(spot.transmitted_fraction, std::pow(2.5 / 3.0, 2), 1.0 / 64);
}

TEST(RealRay, OffAxisImageHeightIsEflTanTheta) {
  Prescription p = read_zemax(lens_data("doublet_thorlabs_AC254-100-A.zmx"));
  p.entrance_pupil_diameter_m = 1e-3;
  const double wavelength = p.primary_wavelength_m();
  const ParaxialResult r = analyse_paraxial(p, wavelength);
  const double theta = 0.01;
  const SpotResult spot = real_ray_spot_rms(p, wavelength, theta, 8);
  EXPECT_NEAR(spot.centroid_y_m, r.efl_m * std::tan(theta), 1e-4 * r.efl_m * theta);
}

}  // namespace
}  // namespace stray::optics
