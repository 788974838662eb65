// Paraxial y–nu trace against closed forms:
//  - a thick singlet in air: 1/f = (n−1)[c1 − c2 + (n−1) t c1 c2 / n], BFL = f (1 − (n−1) t c1 / n),
//    front focal point at −f (1 + (n−1) t c2 / n), principal planes between;
//  - a stop behind a plane window of thickness t appears at the apparent depth t/n (entrance pupil),
//    unmagnified;
//  - a stop behind a thin-ish lens: the entrance pupil is the stop's image through the lens
//    (Newtonian imaging, magnification m = f / (f − d));
//  - a concave mirror of radius R focuses a collimated beam at R/2 (EFL = −R/2 with the light
//    returning towards −z);
//  - f-number = EFL / EPD; the pupil comes from the file's ENPD, else EFL/FNUM, else the stop.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "optics/paraxial.h"
#include "tests/optics/test_files.h"

namespace stray::optics {
namespace {

using testing::make_surface;

Prescription singlet(double r1, double r2, double t, double back) {
  Prescription p;
  p.surfaces.push_back(make_surface(r1, t, material_from_name("N-BK7", GlassCatalog::standard()), 0.0127));
  p.surfaces.push_back(make_surface(r2, back, Material::air(), 0.0127));
  return p;
}

TEST(Paraxial, ThickSingletMatchesTheThickLensFormula) {
  const double wavelength = 587.5618e-9;
  const double n = GlassCatalog::standard().index("N-BK7", wavelength);
  for (const auto& [r1, r2, t] : std::vector<std::tuple<double, double, double>>{
           {0.050, -0.080, 0.006}, {0.0257, INFINITY, 0.00534}, {-0.1, -0.03, 0.004}, {0.04, 0.06, 0.01}}) {
    const Prescription p = singlet(r1, r2, t, 0.05);
    const ParaxialResult r = analyse_paraxial(p, wavelength);
    const double c1 = 1 / r1, c2 = std::isinf(r2) ? 0.0 : 1 / r2;
    const double f = 1.0 / ((n - 1) * (c1 - c2 + (n - 1) * t * c1 * c2 / n));
    EXPECT_NEAR(r.efl_m, f, 1e-12 * std::abs(f)) << r1 << " " << r2;
    EXPECT_NEAR(r.bfl_m, f * (1 - (n - 1) * t * c1 / n), 1e-12 * std::abs(f));
    EXPECT_NEAR(r.front_focal_z_m, -f * (1 + (n - 1) * t * c2 / n), 1e-12 * std::abs(f));
    // The first surface is the stop: the pupil sits on it, 2 × its semi-diameter wide.
    EXPECT_NEAR(r.entrance_pupil_z_m, 0.0, 1e-15);
    EXPECT_NEAR(r.entrance_pupil_diameter_m, 0.0254, 1e-15);
    EXPECT_NEAR(r.f_number, std::abs(f) / 0.0254, 1e-9);
    EXPECT_NEAR(r.total_track_m, t + 0.05, 1e-15);
    EXPECT_NEAR(r.paraxial_image_z_m, t + r.bfl_m, 1e-15);
    EXPECT_NEAR(r.image_plane_defocus_m, 0.05 - r.bfl_m, 1e-15);
    EXPECT_DOUBLE_EQ(r.marginal_heights_m.front(), 0.0127);
  }
}

TEST(Paraxial, StopBehindAWindowAppearsAtTheApparentDepth) {
  const double wavelength = 550e-9;
  Prescription p;
  p.surfaces.push_back(make_surface(INFINITY, 0.01, material_from_name("N-BK7", GlassCatalog::standard()), 0.02));
  p.surfaces.push_back(make_surface(INFINITY, 0.02, Material::air(), 0.004));
  p.surfaces.push_back(make_surface(INFINITY, 0.01, Material::air(), 0.003));
  p.surfaces[2].is_stop = true;
  const double n = p.index_after(0, wavelength);
  const ParaxialResult r = analyse_paraxial(p, wavelength);
  EXPECT_NEAR(r.entrance_pupil_z_m, 0.01 / n + 0.02, 1e-15);
  EXPECT_NEAR(r.entrance_pupil_diameter_m, 0.006, 1e-15);
  EXPECT_TRUE(std::isinf(r.efl_m));  // afocal
}

TEST(Paraxial, EntrancePupilIsTheStopImagedThroughTheLens) {
  // A thin lens (t = 0) of focal length f, the stop a distance d behind it: the stop's
  // image lies at z = d f / (f − d) (behind the lens, virtual) and is magnified by f / (f − d).
  const double wavelength = 587.5618e-9;
  Prescription p = singlet(0.1, -0.1, 0.0, 0.02);
  p.surfaces.push_back(make_surface(INFINITY, 0.05, Material::air(), 0.004));
  p.surfaces[2].is_stop = true;
  const ParaxialResult r = analyse_paraxial(p, wavelength);
  const double f = r.efl_m, d = 0.02;
  EXPECT_NEAR(r.entrance_pupil_z_m, d * f / (f - d), 1e-15);
  EXPECT_NEAR(r.entrance_pupil_diameter_m, 0.008 * f / (f - d), 1e-15);
  // The chief ray crosses the axis at the stop.
  EXPECT_NEAR(r.chief_heights_m_per_rad[2], 0.0, 1e-15);
}

TEST(Paraxial, PupilFromTheFileAndFNumber) {
  const double wavelength = 587.5618e-9;
  Prescription p = singlet(0.05, -0.08, 0.006, 0.05);
  const double f = analyse_paraxial(p, wavelength).efl_m;
  p.entrance_pupil_diameter_m = 0.01;
  EXPECT_NEAR(analyse_paraxial(p, wavelength).f_number, f / 0.01, 1e-12);
  EXPECT_NEAR(analyse_paraxial(p, wavelength).stop_limited_epd_m, 0.0254, 1e-15);
  p.entrance_pupil_diameter_m.reset();
  p.image_f_number = 4.0;
  EXPECT_NEAR(analyse_paraxial(p, wavelength).entrance_pupil_diameter_m, f / 4.0, 1e-15);
  p.image_f_number.reset();
  p.surfaces[0].semi_diameter_m.reset();
  EXPECT_THROW(analyse_paraxial(p, wavelength), InputError);  // no pupil anywhere
}

TEST(Paraxial, ConcaveMirrorFocusesAtHalfItsRadius) {
  // Concave towards the incoming light: centre of curvature at z = −0.2 m, R = −0.2.
  Prescription p;
  p.surfaces.push_back(make_surface(-0.2, -0.1, Material::mirror(), 0.02));
  const ParaxialResult r = analyse_paraxial(p, 550e-9);
  EXPECT_NEAR(r.bfl_m, -0.1, 1e-15);
  EXPECT_NEAR(r.paraxial_image_z_m, -0.1, 1e-15);
  EXPECT_NEAR(std::abs(r.efl_m), 0.1, 1e-15);
  EXPECT_NEAR(r.image_plane_defocus_m, 0.0, 1e-15);
}

}  // namespace
}  // namespace stray::optics
