// The Sellmeier law n² − 1 = Σ B_j λ²/(λ² − C_j) with the catalogue's coefficients gives the n_d
// (587.56 nm) that SCHOTT and Malitson publish, to 1e-5 (the 5th decimal the datasheets print), and
// V_d = (n_d − 1)/(n_F − n_C) to the 2nd decimal they print. A model glass reproduces its n_d exactly
// at the d line and its V_d exactly from the F and C lines (it is linear in 1/λ² through n_d).
// Unknown names are refused with the nearest names (edit distance); aliases resolve to their glass.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "optics/glass_catalog.h"
#include "test_files.h"

namespace stray::optics {
namespace {
using namespace stray::optics::testing;

TEST(GlassCatalog, SellmeierGivesThePublishedIndexAtTheDLine) {
  const GlassCatalog& catalog = GlassCatalog::standard();
  const std::vector<std::pair<const char*, double>> published = {
      {"N-BK7", 1.51680}, {"N-SF5", 1.67271}, {"F2", 1.62004},     {"FUSED_SILICA", 1.45846},
      {"N-SK16", 1.62041}, {"N-LAK9", 1.69100}, {"N-SF2", 1.64769}, {"N-LAK22", 1.65113},
      {"N-SF6", 1.80518}, {"N-BAK1", 1.57250}, {"N-BALF4", 1.57956}, {"SF5", 1.67270}};
  for (const auto& [name, nd] : published) EXPECT_NEAR(catalog.index(name, kLineD_m), nd, 1e-5) << name;
}

TEST(GlassCatalog, EveryStatedNdAndVdIsReproduced) {
  const GlassCatalog& catalog = GlassCatalog::standard();
  int checked = 0;
  for (const Glass& g : catalog.glasses()) {
    if (g.nd == 0.0) continue;
    EXPECT_NEAR(g.index(kLineD_m), g.nd, 1e-5) << g.name;
    EXPECT_NEAR(g.abbe_number(), g.vd, 0.006) << g.name;
    ++checked;
  }
  EXPECT_EQ(checked, 17);  // the SCHOTT glasses; the crystals state no n_d in the file
  // Crystals, against the rounded values their datasheets quote: fused silica V_d 67.8, CaF2
  // n_d 1.4338 and V_d 95, sapphire (ordinary ray) n_d 1.7682.
  EXPECT_NEAR(catalog.find("FUSED_SILICA").abbe_number(), 67.8, 0.05);
  EXPECT_NEAR(catalog.index("CAF2", kLineD_m), 1.4338, 1e-4);
  EXPECT_NEAR(catalog.find("CAF2").abbe_number(), 95.0, 0.5);
  EXPECT_NEAR(catalog.index("SAPPHIRE", kLineD_m), 1.7682, 1e-4);
}

TEST(GlassCatalog, AliasesAndCaseResolveToTheGlass) {
  const GlassCatalog& catalog = GlassCatalog::standard();
  EXPECT_EQ(catalog.find("n-bk7").name, "N-BK7");
  for (const char* alias : {"BK7", "K9", "H-K9L", "N-BK7HT"}) EXPECT_EQ(catalog.find(alias).name, "N-BK7") << alias;
  for (const char* alias : {"SILICA", "F_SILICA", "fused silica", "SiO2"})
    EXPECT_EQ(catalog.find(alias).name, "FUSED_SILICA") << alias;
  EXPECT_EQ(catalog.find("N-SF6HT").name, "N-SF6");
  EXPECT_EQ(catalog.find("Al2O3").name, "SAPPHIRE");
  EXPECT_EQ(catalog.aliases().at("K9"), "N-BK7");
  EXPECT_EQ(catalog.try_find("N-BK8"), nullptr);
}

TEST(GlassCatalog, UnknownGlassSuggestsTheNearestNames) {
  const GlassCatalog& catalog = GlassCatalog::standard();
  try {
    catalog.find("N-BK8");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'N-BK8'"), std::string::npos) << m;
    EXPECT_NE(m.find("N-BK7"), std::string::npos) << m;
  }
  EXPECT_EQ(catalog.closest_names("NSF11", 1).at(0), "N-SF11");
  EXPECT_EQ(catalog.closest_names("lak22", 1).at(0), "N-LAK22");
}

TEST(GlassCatalog, IndexOutsideTheDataRangeIsRefused) {
  const Glass& g = GlassCatalog::standard().find("N-SF6");  // 370 nm to 2.5 µm
  EXPECT_THROW(g.index(300e-9), InputError);
  EXPECT_THROW(g.index(3e-6), InputError);
  EXPECT_NO_THROW(g.index(370e-9));
  // Normal dispersion in the visible: the index falls with wavelength.
  EXPECT_GT(g.index(kLineF_m), g.index(kLineD_m));
  EXPECT_GT(g.index(kLineD_m), g.index(kLineC_m));
}

TEST(ModelGlass, ReproducesNdAndVdExactly) {
  const Glass g = model_glass("model", 1.6207046508789062, 60.27947998046875);
  EXPECT_EQ(g.index(kLineD_m), 1.6207046508789062);
  EXPECT_NEAR(g.abbe_number(), 60.27947998046875, 1e-9);
  // Linear in 1/λ²: n(λ) − n_d ∝ λ⁻² − λ_d⁻².
  const double l = 450e-9;
  const double expected = 1.6207046508789062 + (0.6207046508789062 / 60.27947998046875) *
                                                   (1 / (l * l) - 1 / (kLineD_m * kLineD_m)) /
                                                   (1 / (kLineF_m * kLineF_m) - 1 / (kLineC_m * kLineC_m));
  EXPECT_NEAR(g.index(l), expected, 1e-15);
  EXPECT_THROW(model_glass("bad", 0.9, 50), InputError);
  EXPECT_THROW(model_glass("bad", 1.5, 0), InputError);
}

TEST(GlassCatalog, BadCatalogueFilesNameFileAndLine) {
  const auto dir = scratch_dir();
  const auto file = dir / "glasses.toml";
  write_text(file, "[[glass]]\nname = \"X\"\nb = [1, 0, 0]\nc_um2 = [0.01, 0, 0]\nwavelength_range_um = [0.3, 2]\ncolour = 1\n");
  try {
    GlassCatalog::load(file);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("glasses.toml:6: unknown key 'colour'"), std::string::npos) << e.what();
  }
  write_text(file, "[[glass]]\nname = \"X\"\nb = [1, 0, 0]\nc_um2 = [0.01, 0, 0]\nresonance_um = [0.1, 0, 0]\nwavelength_range_um = [0.3, 2]\n");
  EXPECT_THROW(GlassCatalog::load(file), InputError);
  write_text(file, "[[glass]]\nname = \"X\"\nb = [1, 0, 0]\nc_um2 = [0.01, 0, 0]\nwavelength_range_um = [0.3, 2]\n"
                   "[[glass]]\nname = \"Y\"\naliases = [\"x\"]\nb = [1, 0, 0]\nc_um2 = [0.01, 0, 0]\nwavelength_range_um = [0.3, 2]\n");
  try {
    GlassCatalog::load(file);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("already the name or an alias of glass 'X'"), std::string::npos) << e.what();
  }
  // resonance_um is squared: b = 1, λ_1 = 0.1 µm gives n² = 1 + λ²/(λ² − 0.01) at λ = 0.5 µm.
  write_text(file, "[[glass]]\nname = \"X\"\nb = [1, 0, 0]\nresonance_um = [0.1, 0, 0]\nwavelength_range_um = [0.3, 2]\n");
  EXPECT_NEAR(GlassCatalog::load(file).index("x", 0.5e-6), std::sqrt(1 + 0.25 / 0.24), 1e-15);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace stray::optics
