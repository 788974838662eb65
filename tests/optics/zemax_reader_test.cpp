// Five real OpticStudio files (tests/data/lenses, byte-identical to their sources) read into
// prescriptions, and their paraxial figures against what the sources state:
//  - AC254-100-A (Thorlabs): EFL 100.1 mm, BFL 97.1 mm at 587.6 nm (DCC-Lab's model of it), to 0.1 %;
//  - LA1131-A (Thorlabs): f = 50 mm nominal (its product page), to 1 %;
//  - the Double Gauss (US 583,336 ex. 2): EFL 49.4 mm (its own merit-function target), to 0.5 %;
//  - Edmund 49-270 (UTF-16LE with BOM): its last DISZ is a paraxial-focus solve, so it is the
//    paraxial BFL OpticStudio computed, to 0.1 % (SCHOTT data here as there);
//  - the Cooke triplet's model glasses (GLAS name 1 0 nd vd) take the inline n_d exactly;
//  - angle fields (FTYP 0): the largest of the fields in use is the field edge (triplet 12°, Double
//    Gauss 24°); the vendor files state only the axis, so none.
// Every refusal names FILE:LINE.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "optics/paraxial.h"
#include "optics/text_encoding.h"
#include "optics/zemax_reader.h"
#include "test_files.h"

namespace stray::optics {
namespace {
using namespace stray::optics::testing;

constexpr double kMm = 1e-3;

TEST(ZemaxReader, ReadsTheFiveFilesWithTheirSurfaceCounts) {
  const std::vector<std::pair<const char*, std::size_t>> files = {
      {"singlet_thorlabs_LA1131-A.zmx", 2},    {"doublet_thorlabs_AC254-100-A.zmx", 3},
      {"doublet_edmund_49270_utf16.zmx", 3},   {"cooke_triplet_optiland_lens1.zmx", 7},
      {"double_gauss_US583336-2.zmx", 12}};
  for (const auto& [name, surfaces] : files) {
    const Prescription p = read_zemax(lens_data(name));
    EXPECT_EQ(p.surfaces.size(), surfaces) << name;  // SURF blocks minus OBJ and IMA
    EXPECT_EQ(p.source, lens_data(name).string());
    const ParaxialResult r = analyse_paraxial(p, p.primary_wavelength_m());
    EXPECT_TRUE(std::isfinite(r.efl_m) && r.efl_m > 0) << name;
  }
}

TEST(ZemaxReader, ThorlabsAchromatAC254_100_A) {
  const Prescription p = read_zemax(lens_data("doublet_thorlabs_AC254-100-A.zmx"));
  EXPECT_EQ(p.name, "AC254-100-A AC254-100-A POSITIVE VISIBLE ACHROMATS: Infinite 100");
  ASSERT_EQ(p.wavelengths_m.size(), 3u);  // FTYP: 3 in use of the 24 WAVM slots
  EXPECT_NEAR(p.primary_wavelength_m(), 587.6e-9, 1e-15);
  EXPECT_EQ(p.surfaces[0].material.name(), "N-BK7");
  EXPECT_EQ(p.surfaces[1].material.name(), "SF5");
  EXPECT_EQ(p.surfaces[2].material.name(), "air");
  EXPECT_TRUE(p.surfaces[0].is_stop);
  EXPECT_NEAR(1 / p.surfaces[0].curvature_per_m, 62.75 * kMm, 1e-9);
  EXPECT_NEAR(p.surfaces[0].thickness_m, 4.0 * kMm, 1e-15);
  EXPECT_NEAR(*p.surfaces[0].semi_diameter_m, 12.7 * kMm, 1e-15);
  EXPECT_NEAR(*p.entrance_pupil_diameter_m, 22.86 * kMm, 1e-15);
  const ParaxialResult r = analyse_paraxial(p, 587.6e-9);
  EXPECT_NEAR(r.efl_m, 100.1 * kMm, 0.001 * 100.1 * kMm) << r.efl_m;
  EXPECT_NEAR(r.bfl_m, 97.1 * kMm, 0.001 * 97.1 * kMm) << r.bfl_m;
  EXPECT_NEAR(r.f_number, r.efl_m / (22.86 * kMm), 1e-12);
}

TEST(ZemaxReader, ThorlabsSingletLA1131_A) {
  const Prescription p = read_zemax(lens_data("singlet_thorlabs_LA1131-A.zmx"));
  const ParaxialResult r = analyse_paraxial(p, p.primary_wavelength_m());
  EXPECT_NEAR(r.efl_m, 50.0 * kMm, 0.01 * 50.0 * kMm) << r.efl_m;
  EXPECT_TRUE(std::isinf(1 / p.surfaces[1].curvature_per_m));  // plano-convex
}

TEST(ZemaxReader, DoubleGaussFNumberPupilAndPickups) {
  const Prescription p = read_zemax(lens_data("double_gauss_US583336-2.zmx"));
  EXPECT_EQ(p.name, "Original Double Gauss");
  EXPECT_EQ(p.stop_index(), 6u);  // SURF 7
  ASSERT_TRUE(p.image_f_number.has_value());
  EXPECT_EQ(*p.image_f_number, 4.5);
  EXPECT_FALSE(p.entrance_pupil_diameter_m.has_value());
  // The rear half picks up the front half with curvature scale −1 (the resolved values are read).
  EXPECT_DOUBLE_EQ(p.surfaces[7].curvature_per_m, -p.surfaces[5].curvature_per_m);
  EXPECT_EQ(p.surfaces[7].material.name(), "N-BALF4");
  EXPECT_EQ(p.surfaces[8].material.name(), "N-BAK1");
  // The file caches SCHOTT's n_d and V_d on its (fixed, solve type 0) GLAS lines.
  EXPECT_NEAR(p.surfaces[1].material.glass.index(kLineD_m), 1.572500121386, 1e-5);
  EXPECT_NEAR(p.surfaces[1].material.glass.abbe_number(), 57.54930998742, 0.01);
  EXPECT_NEAR(p.surfaces[4].material.glass.index(kLineD_m), 1.579559355877, 1e-5);
  const ParaxialResult r = analyse_paraxial(p, p.primary_wavelength_m());
  EXPECT_NEAR(r.efl_m, 49.4 * kMm, 0.005 * 49.4 * kMm) << r.efl_m;
  EXPECT_NEAR(r.entrance_pupil_diameter_m, r.efl_m / 4.5, 1e-15);
  EXPECT_NEAR(r.f_number, 4.5, 1e-12);
}

TEST(ZemaxReader, Edmund49270Utf16AndItsParaxialFocusSolve) {
  const auto file = lens_data("doublet_edmund_49270_utf16.zmx");
  const std::string bytes = read_text(file);
  ASSERT_EQ(detect_text_encoding(bytes), TextEncoding::utf16le);
  const Prescription p = read_zemax(file);
  EXPECT_EQ(p.name, "49270 Achromatic Lens");
  ASSERT_EQ(p.wavelengths_m.size(), 1u);
  EXPECT_NEAR(p.primary_wavelength_m(), 587.6e-9, 1e-15);
  EXPECT_EQ(p.surfaces[0].material.name(), "N-LAK22");
  EXPECT_EQ(p.surfaces[1].material.name(), "N-SF6");
  EXPECT_NEAR(*p.entrance_pupil_diameter_m, 3.0 * kMm, 1e-15);
  EXPECT_NEAR(*p.surfaces[0].semi_diameter_m, 1.25 * kMm, 1e-15);  // CLAP 0 1.25 0
  const double last_disz = 2.9932047030897055 * kMm;  // DISZ under MAZH 0 0
  EXPECT_NEAR(p.surfaces.back().thickness_m, last_disz, 1e-18);
  const ParaxialResult r = analyse_paraxial(p, p.primary_wavelength_m());
  EXPECT_NEAR(r.bfl_m, last_disz, 0.001 * last_disz) << r.bfl_m;
  EXPECT_NEAR(r.efl_m, 4.5 * kMm, 0.02 * 4.5 * kMm) << r.efl_m;  // "3 X 4.5" in its NOTE, nominal
}

TEST(ZemaxReader, CookeTripletModelGlassesAndFloat32Numbers) {
  const Prescription p = read_zemax(lens_data("cooke_triplet_optiland_lens1.zmx"));
  EXPECT_EQ(p.stop_index(), 4u);  // SURF 5, a plane between the second and third elements
  EXPECT_NEAR(*p.entrance_pupil_diameter_m, 8.333333969116211 * kMm, 1e-18);
  for (const Surface& s : p.surfaces) EXPECT_FALSE(s.semi_diameter_m.has_value());  // no DIAM lines
  const Glass& g = p.surfaces[0].material.glass;
  EXPECT_EQ(g.dispersion, Dispersion::model);
  EXPECT_EQ(g.index(kLineD_m), 1.6207046508789062);
  EXPECT_NEAR(g.abbe_number(), 60.27947998046875, 1e-9);
  EXPECT_EQ(p.surfaces[5].material.glass.index(kLineD_m), 1.6906219720840454);  // N-LAK9 model
  EXPECT_NEAR(p.wavelengths_m[0], 0.48613269999999997e-6, 1e-20);
  EXPECT_EQ(p.primary_wavelength, 1u);
}

TEST(ZemaxReader, LargestAngleFieldIsTheFieldEdge) {
  const double deg = M_PI / 180.0;
  EXPECT_NEAR(*read_zemax(lens_data("cooke_triplet_optiland_lens1.zmx")).max_field_angle_rad, 12.000000333930423 * deg, 1e-15);
  EXPECT_NEAR(*read_zemax(lens_data("double_gauss_US583336-2.zmx")).max_field_angle_rad, 24.0 * deg, 1e-15);
  for (const char* f : {"singlet_thorlabs_LA1131-A.zmx", "doublet_thorlabs_AC254-100-A.zmx", "doublet_edmund_49270_utf16.zmx"})
    EXPECT_FALSE(read_zemax(lens_data(f)).max_field_angle_rad.has_value()) << f;
}

}  // namespace
}  // namespace stray::optics
