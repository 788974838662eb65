// What the .zmx reader refuses, and how: anything on a surface that changes the optics and is not
// modelled (other surface types, decenters, PARM on a STANDARD surface, annular apertures, a finite
// object, a curved image, unknown glasses) is an InputError "FILE:LINE: ...". What it reads
// besides the five real files: UNIT scaling (IN: 25.4 mm), EVENASPH terms scaled to SI
// (a_i [lens unit^(1−2i)] × unit^(1−2i)), GLAS MIRROR, WAVL, the same file in UTF-16BE without a BOM.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "optics/paraxial.h"
#include "optics/zemax_reader.h"

namespace stray::optics {
namespace {

// A plano-convex N-BK7 singlet; `extra` is inserted as the last record of SURF 1 (line 11).
std::string singlet_zmx(const std::string& extra = "", const std::string& type = "STANDARD") {
  return "VERS 120928 0 30221\n"        // 1
         "MODE SEQ\n"                    // 2
         "UNIT MM X W X CM MR CPMM\n"    // 3
         "ENPD 10\n"                     // 4
         "SURF 0\n"                      // 5
         "  DISZ INFINITY\n"             // 6
         "SURF 1\n"                      // 7
         "  TYPE " + type + "\n"         // 8
         "  CURV 0.02 0 0 0 0 \"\"\n"    // 9
         "  DISZ 5\n"                    // 10
         "  GLAS N-BK7 0 0 1.5168 64.17\n" + extra +  // 11
         "SURF 2\n"
         "  DISZ 95\n"
         "SURF 3\n"
         "  DISZ 0\n";
}

std::string message_of(const std::string& text) {
  try {
    parse_zemax(text, "lens.zmx");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ZemaxErrors, UnsupportedThingsNameFileAndLine) {
  EXPECT_NE(message_of(singlet_zmx("", "COORDBRK")).find("lens.zmx:8: surface 1: TYPE COORDBRK is not supported"),
            std::string::npos) << message_of(singlet_zmx("", "COORDBRK"));
  EXPECT_NE(message_of(singlet_zmx("", "TOROIDAL")).find("lens.zmx:8:"), std::string::npos);
  const std::string decenter = message_of(singlet_zmx("  DECX 0.5\n"));
  EXPECT_NE(decenter.find("lens.zmx:12: surface 1: record 'DECX' is not supported"), std::string::npos) << decenter;
  const std::string parm = message_of(singlet_zmx("  PARM 2 1e-5\n"));
  EXPECT_NE(parm.find("lens.zmx:12:"), std::string::npos) << parm;
  EXPECT_NE(parm.find("not supported"), std::string::npos) << parm;
  EXPECT_EQ(message_of(singlet_zmx("  PARM 2 0\n")), "(no error)");  // a zero PARM changes nothing
  EXPECT_NE(message_of(singlet_zmx("  CLAP 1 5 0\n")).find("lens.zmx:12: surface 1: an annular aperture"), std::string::npos);
  const std::string glass = message_of(singlet_zmx("  GLAS N-BK8 0 0\n"));
  EXPECT_NE(glass.find("lens.zmx:12: surface 1: glass 'N-BK8' is not in the catalogue"), std::string::npos) << glass;
  EXPECT_NE(glass.find("N-BK7"), std::string::npos) << glass;
  EXPECT_NE(message_of(singlet_zmx("  CURV zero\n")).find("lens.zmx:12: CURV: 'zero' is not a finite number"), std::string::npos);

  std::string finite = singlet_zmx();
  finite.replace(finite.find("DISZ INFINITY"), 13, "DISZ 1000");
  EXPECT_NE(message_of(finite).find("lens.zmx:6: the object must be at infinity"), std::string::npos) << message_of(finite);
  std::string curved = singlet_zmx();
  curved.replace(curved.rfind("  DISZ 0\n"), 9, "  CURV 0.01\n  DISZ 0\n");
  EXPECT_NE(message_of(curved).find("lens.zmx:15: SURF 3: a curved image surface is not supported"), std::string::npos)
      << message_of(curved);
  EXPECT_NE(message_of("MODE NSC\n").find("lens.zmx:1: MODE NSC"), std::string::npos);
  EXPECT_NE(message_of("UNIT FT\n").find("lens.zmx:1: UNIT 'FT'"), std::string::npos);
  EXPECT_NE(message_of("SURF 0\n  DISZ INFINITY\nSURF 2\n").find("lens.zmx:3: SURF 2 where SURF 1 was expected"), std::string::npos);
  EXPECT_NE(message_of("MODE SEQ\n").find("lens.zmx: 0 SURF blocks"), std::string::npos);
  EXPECT_NE(message_of(singlet_zmx() + "CURV 0.1\n").find("lens.zmx:16: CURV outside a SURF block"), std::string::npos);
}

TEST(ZemaxErrors, CosmeticAndMeritFunctionRecordsAreSkipped) {
  const std::string text = singlet_zmx("  COMM a comment\n  COAT THORA\n  MIRR 2 0\n  HIDE 0 0\n  PZUP 6.0 1 0 0\n") +
                           "BLNK \nEFLY 2 13 0 0 0 0 4.94E+1 9.9E+1 0 0\nTOL TOFF   0   0  0  0   0 0 0\n";
  const Prescription p = parse_zemax(text, "lens.zmx");
  ASSERT_EQ(p.surfaces.size(), 2u);
  EXPECT_NEAR(p.surfaces[0].curvature_per_m, 20.0, 1e-12);
  EXPECT_EQ(p.surfaces[0].material.kind, MaterialKind::glass);
  EXPECT_EQ(p.surfaces[0].material.name(), "N-BK7");  // MIRR is the drawn substrate, not a mirror
  EXPECT_FALSE(p.surfaces[0].coating_reflectance.has_value());
  EXPECT_EQ(p.wavelengths_m.size(), 1u);  // no wavelength records: the default 550 nm
}

TEST(ZemaxErrors, UnitsAsphereMirrorAndWavl) {
  std::string inches = singlet_zmx("  DIAM 0.5 1 0 0 1 \"\"\n");
  inches.replace(inches.find("UNIT MM"), 7, "UNIT IN");
  const Prescription p = parse_zemax(inches + "WAVL 0.4861 0.5876 0.6563\nPWAV 2\n", "lens.zmx");
  EXPECT_NEAR(p.surfaces[0].curvature_per_m, 0.02 / 0.0254, 1e-12);
  EXPECT_NEAR(p.surfaces[0].thickness_m, 5 * 0.0254, 1e-15);
  EXPECT_NEAR(*p.surfaces[0].semi_diameter_m, 0.5 * 0.0254, 1e-15);
  EXPECT_NEAR(*p.entrance_pupil_diameter_m, 10 * 0.0254, 1e-15);
  ASSERT_EQ(p.wavelengths_m.size(), 3u);
  EXPECT_NEAR(p.primary_wavelength_m(), 0.5876e-6, 1e-18);

  // EVENASPH: PARM 2 is the r⁴ term; in mm⁻³ it scales by (1e-3)^(1−4) = 1e9 to m⁻³.
  const Prescription a = parse_zemax(singlet_zmx("  CONI -0.5\n  PARM 1 0\n  PARM 2 3e-6\n  PARM 3 -2e-9\n", "EVENASPH"), "a.zmx");
  ASSERT_EQ(a.surfaces[0].aspheric.size(), 3u);
  EXPECT_EQ(a.surfaces[0].aspheric[0], 0.0);
  EXPECT_NEAR(a.surfaces[0].aspheric[1], 3e-6 * 1e9, 1e-6);
  EXPECT_NEAR(a.surfaces[0].aspheric[2], -2e-9 * 1e15, 1e-3);
  EXPECT_EQ(a.surfaces[0].conic, -0.5);
  // The sag in metres equals the sag in millimetres scaled: z_mm(r_mm) = conic + 3e-6 r⁴ − 2e-9 r⁶.
  const double r_mm = 4.0, c = 0.02, k = -0.5;
  const double z_mm = c * r_mm * r_mm / (1 + std::sqrt(1 - (1 + k) * c * c * r_mm * r_mm)) + 3e-6 * std::pow(r_mm, 4) -
                      2e-9 * std::pow(r_mm, 6);
  EXPECT_NEAR(a.surfaces[0].sag_m(r_mm * 1e-3), z_mm * 1e-3, 1e-15);
  EXPECT_NE(message_of(singlet_zmx("  PARM 9 1e-3\n", "EVENASPH")).find("lens.zmx:12: surface 1: EVENASPH has PARM 1 to 8"),
            std::string::npos);

  std::string mirror = singlet_zmx();
  mirror.replace(mirror.find("GLAS N-BK7 0 0 1.5168 64.17"), 27, "GLAS MIRROR 0 0");
  mirror.replace(mirror.find("  DISZ 95"), 9, "  DISZ -95");
  const Prescription m = parse_zemax(mirror, "m.zmx");
  EXPECT_EQ(m.surfaces[0].material.kind, MaterialKind::mirror);
  EXPECT_EQ(m.direction_after(1), -1);
}

TEST(ZemaxErrors, Utf16WithoutBomAndCrlfReadLikeAscii) {
  const std::string ascii = singlet_zmx();
  std::string crlf, utf16be;
  for (char ch : ascii) {
    if (ch == '\n') crlf += '\r';
    crlf += ch;
  }
  for (char ch : crlf) utf16be += '\0', utf16be += ch;
  const Prescription a = parse_zemax(ascii, "a.zmx");
  const Prescription b = parse_zemax(utf16be, "b.zmx");
  ASSERT_EQ(a.surfaces.size(), b.surfaces.size());
  for (std::size_t i = 0; i < a.surfaces.size(); ++i) {
    EXPECT_EQ(a.surfaces[i].curvature_per_m, b.surfaces[i].curvature_per_m);
    EXPECT_EQ(a.surfaces[i].thickness_m, b.surfaces[i].thickness_m);
    EXPECT_EQ(a.surfaces[i].material.name(), b.surfaces[i].material.name());
  }
  EXPECT_EQ(*a.entrance_pupil_diameter_m, *b.entrance_pupil_diameter_m);
}

}  // namespace
}  // namespace stray::optics
