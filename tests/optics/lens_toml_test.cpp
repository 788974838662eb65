// TOML lens files (docs/cli.md "Lens files (TOML)"): a hand-written plano-convex N-BK7 singlet gives the
// same prescription, and so the same paraxial EFL/BFL to rounding, as the Thorlabs LA1131-A .zmx it
// copies (R = 1/0.03883495… mm = 25.75 mm, 5.34 mm thick, Ø 25.4 mm). Every unknown key or bad value
// is refused naming FILE:LINE and the key; the format's defaults (550 nm, stop on the first surface,
// conic 0, uncoated, no scatter) hold; a surface's scatter, roughness_nm and cleanliness_level keys
// join into one model in that order, with the place they were stated for later errors.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "optics/lens_file.h"
#include "optics/lens_toml.h"
#include "optics/paraxial.h"
#include "optics/zemax_reader.h"
#include "test_files.h"

namespace stray::optics {
namespace {
using namespace stray::optics::testing;

const char* kSinglet = R"(name = "LA1131-A by hand"
wavelength_nm = 587.6

[[surface]]
radius_mm = 25.75
thickness_mm = 5.34
material = "N-BK7"
semi_diameter_mm = 12.7
stop = true

[[surface]]
radius_mm = inf
thickness_mm = 44.20486329487
material = "air"
semi_diameter_mm = 12.7
)";

std::string message_of(const std::string& text) {
  try {
    parse_lens_toml(text, "lens.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(LensToml, HandWrittenSingletEqualsTheZemaxFile) {
  const Prescription t = parse_lens_toml(kSinglet, "lens.toml");
  const Prescription z = read_zemax(lens_data("singlet_thorlabs_LA1131-A.zmx"));
  EXPECT_EQ(t.name, "LA1131-A by hand");
  ASSERT_EQ(t.surfaces.size(), z.surfaces.size());
  for (std::size_t i = 0; i < t.surfaces.size(); ++i) {
    const Surface &a = t.surfaces[i], &b = z.surfaces[i];
    EXPECT_NEAR(a.curvature_per_m, b.curvature_per_m, 1e-12 * std::abs(b.curvature_per_m)) << i;
    EXPECT_EQ(a.conic, b.conic);
    EXPECT_NEAR(a.thickness_m, b.thickness_m, 1e-18);
    EXPECT_EQ(a.material.name(), b.material.name());
    EXPECT_NEAR(*a.semi_diameter_m, *b.semi_diameter_m, 1e-18);
    EXPECT_EQ(a.is_stop, b.is_stop);
  }
  EXPECT_NEAR(t.primary_wavelength_m(), z.primary_wavelength_m(), 1e-20);
  EXPECT_TRUE(t.wavelengths_given);  // wavelength_nm
  EXPECT_TRUE(z.wavelengths_given);  // the WAVM lines
  const ParaxialResult rt = analyse_paraxial(t, t.primary_wavelength_m());
  const ParaxialResult rz = analyse_paraxial(z, z.primary_wavelength_m());
  EXPECT_NEAR(rt.efl_m, rz.efl_m, 1e-12 * rz.efl_m);
  EXPECT_NEAR(rt.bfl_m, rz.bfl_m, 1e-12 * rz.bfl_m);
  // The TOML states no pupil: the stop's 12.7 mm makes it 25.4 mm; the .zmx says ENPD 22.86.
  EXPECT_NEAR(rt.entrance_pupil_diameter_m, 0.0254, 1e-15);
  EXPECT_NEAR(rz.entrance_pupil_diameter_m, 0.02286, 1e-15);
}

TEST(LensToml, DefaultsAndOptionalKeys) {
  const Prescription p = parse_lens_toml(R"(
[[surface]]
curvature_per_mm = 0.02
conic = -1
thickness_mm = 3
material = "model:1.6,40"
semi_diameter_mm = 5
coating = "ar:0.005"
[[surface]]
thickness_mm = 20
material = "air"
semi_diameter_mm = 5
coating = "uncoated"
)", "lens.toml");
  EXPECT_NEAR(p.primary_wavelength_m(), 550e-9, 1e-20);
  EXPECT_FALSE(p.wavelengths_given);  // 550 nm is assumed, not read
  EXPECT_EQ(p.stop_index(), 0u);
  EXPECT_NEAR(p.surfaces[0].curvature_per_m, 20.0, 1e-12);
  EXPECT_EQ(p.surfaces[0].conic, -1.0);
  EXPECT_EQ(p.surfaces[0].material.glass.dispersion, Dispersion::model);
  EXPECT_EQ(*p.surfaces[0].coating_reflectance, 0.005);
  EXPECT_FALSE(p.surfaces[1].coating_reflectance.has_value());
  EXPECT_EQ(p.surfaces[1].curvature_per_m, 0.0);  // no radius: a plane
}

TEST(LensToml, ScatterKeysJoinIntoOneModel) {
  const Prescription p = parse_lens_toml(R"([[surface]]
radius_mm = 50
thickness_mm = 4
material = "N-BK7"
semi_diameter_mm = 10
scatter = "abg:1e-4,1e-3,2"
roughness_nm = 1.5
cleanliness_level = 300
[[surface]]
thickness_mm = 90
material = "air"
semi_diameter_mm = 10
roughness_nm = 0.8
[[surface]]
thickness_mm = 1
material = "air"
semi_diameter_mm = 10
scatter = "none"
)", "lens.toml");
  EXPECT_EQ(p.surfaces[0].scatter, "abg:1e-4,1e-3,2+roughness:1.5+cl:300");
  EXPECT_EQ(p.surfaces[0].scatter_context, "lens.toml:1: surface 1 scatter");
  EXPECT_EQ(p.surfaces[1].scatter, "roughness:0.8");
  EXPECT_EQ(p.surfaces[2].scatter, "none");
  const Prescription plain = parse_lens_toml(kSinglet, "lens.toml");
  EXPECT_TRUE(plain.surfaces[0].scatter.empty());
}

TEST(LensToml, ErrorsNameLineAndKey) {
  const std::string head = "wavelength_nm = 550\n[[surface]]\n";  // the surface's keys start on line 3
  const std::string rest = "thickness_mm = 4\nmaterial = \"N-BK7\"\nsemi_diameter_mm = 12.7\n";
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases = {
      {head + "radius_mn = 50\n" + rest, "lens.toml:3: surface 1: key 'radius_mn': unknown key"},
      {head + "radius_mm = 50\ncurvature_per_mm = 0.02\n" + rest,
       "lens.toml:4: surface 1: key 'curvature_per_mm': give radius_mm or curvature_per_mm, not both"},
      {head + "radius_mm = 0\n" + rest, "lens.toml:3: surface 1: key 'radius_mm': 0 is not a radius"},
      {head + "radius_mm = nan\n" + rest, "lens.toml:3: surface 1: key 'radius_mm': NaN is not a value"},
      {head + "thickness_mm = 4\nmaterial = \"N-BK7\"\nsemi_diameter_mm = -12.7\n",
       "lens.toml:5: surface 1: key 'semi_diameter_mm': -12.7 must be positive"},
      {head + "thickness_mm = 4\nmaterial = \"NBK7\"\nsemi_diameter_mm = 12.7\n",
       "lens.toml:4: surface 1: key 'material': glass 'NBK7' is not in the catalogue; nearest names: N-BK7"},
      {head + "thickness_mm = \"4\"\nmaterial = \"N-BK7\"\nsemi_diameter_mm = 12.7\n",
       "lens.toml:3: surface 1: key 'thickness_mm': expected a number"},
      {head + rest + "coating = \"ar:2\"\n", "lens.toml:6: surface 1: key 'coating': 'ar:2' is not \"ar:R\""},
      {head + rest + "stop = 1\n", "lens.toml:6: surface 1: key 'stop': expected true or false"},
      {head + "material = \"N-BK7\"\nsemi_diameter_mm = 12.7\n", "lens.toml:2: surface 1: key 'thickness_mm' is required"},
      {head + rest + "stop = true\n[[surface]]\n" + rest + "stop = true\n",
       "lens.toml:7: surface 2: key 'stop': a second stop"},
      {head + rest + "roughness_nm = 0\n", "lens.toml:6: surface 1: key 'roughness_nm': 0 nm rms is outside (0, 100]"},
      {head + rest + "cleanliness_level = 2000\n",
       "lens.toml:6: surface 1: key 'cleanliness_level': 2000 is outside the IEST-STD-CC1246E levels [1, 1000]"},
      {head + rest + "scatter = \"cl 300\"\n", "lens.toml:6: surface 1: key 'scatter': 'cl 300' is not a scatter model"},
      {head + rest + "scatter = 3\n", "lens.toml:6: surface 1: key 'scatter': expected a string"},
      {head + rest + "scatter = \"none\"\nroughness_nm = 1\n", "surface 1: scatter = \"none\" with roughness_nm"},
      {"wavelength = 550\n", "lens.toml:1: unknown key 'wavelength'"},
      {"wavelength_nm = -5\n", "lens.toml:1: key 'wavelength_nm': expected a positive number"},
      {"name = \"x\"\n", "lens.toml: no [[surface]] tables"},
      {"[[surface]\n", "lens.toml:1:"},
  };
  for (const Case& c : cases) {
    const std::string m = message_of(c.text);
    EXPECT_NE(m.find(c.expected), std::string::npos) << "expected: " << c.expected << "\n     got: " << m;
  }
}

TEST(LensFile, ChoosesTheReaderByExtension) {
  const auto dir = scratch_dir();
  write_text(dir / "singlet.toml", kSinglet);
  EXPECT_EQ(read_lens_file(dir / "singlet.toml").surfaces.size(), 2u);
  EXPECT_EQ(read_lens_file(lens_data("doublet_thorlabs_AC254-100-A.zmx")).surfaces.size(), 3u);
  // Saved as UTF-16LE with a BOM (as some Windows editors do), it reads the same.
  std::string utf16 = "\xFF\xFE";
  for (char ch : std::string(kSinglet)) utf16 += ch, utf16 += '\0';
  write_text(dir / "utf16.toml", utf16);
  EXPECT_EQ(read_lens_file(dir / "utf16.toml").surfaces[0].curvature_per_m,
            read_lens_file(dir / "singlet.toml").surfaces[0].curvature_per_m);
  write_text(dir / "singlet.txt", kSinglet);
  EXPECT_THROW(read_lens_file(dir / "singlet.txt"), InputError);
  EXPECT_THROW(read_lens_file(dir / "absent.toml"), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace stray::optics
