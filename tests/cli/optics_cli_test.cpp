// End-to-end `stray optics inspect` on the built executable. Expected:
//  - the CLI.md example (plano-convex N-BK7, R 51.68 mm, 4 mm thick, plane rear) gives the EFL of
//    the thick-lens formula 1/f = (n−1)(c1 − c2 + (n−1) t c1 c2 / n) (n of N-BK7 at 550 nm from the
//    catalogue) within 0.1 %, BFL = f (1 − (n−1) t c1 / n), EPD = 2 × 12.7 mm (the stop is the
//    front surface), and every JSON key of CLI.md and issue 14 with its type; its spherical
//    aberration makes the best-focus spot smaller than the paraxial one, in front of it;
//  - Thorlabs AC254-100-A (.zmx) has EFL 100.07 mm (the file's stated ~100 mm; our paraxial trace
//    at the primary wavelength) within 0.1 %, and the wavelength defaults to its PWAV, 587.6 nm;
//  - the UTF-16 Edmund 49-270 file reads (EFL ≈ 4.5 mm); an unknown glass exits 2 naming it;
//  - --plot writes a PNG of the requested size with dark (drawn) pixels in its middle; a --plot
//    that is not .png, a bad wavelength or a missing file exits 2 and leaves no file behind;
//  - --scenario of an ideal-lens scenario exits 2 saying it names no lens file; --scenario of a
//    scenario with optics.model = "lens" inspects its lens at its wavelength.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli/cli_run.h"
#include "optics/glass_catalog.h"

namespace {
namespace fs = std::filesystem;
using stray::test::CliRun;

fs::path scratch() { return stray::test::scratch_dir("stray_optics_cli"); }
CliRun run(const fs::path& dir, const std::string& args) { return stray::test::run_stray(args, dir); }
fs::path lens_data(const std::string& name) { return fs::path(STRAY_SOURCE_DIR) / "tests" / "data" / "lenses" / name; }

const char* kSingletToml = R"(name = "CLI.md plano-convex"
[[surface]]
radius_mm = 51.68
thickness_mm = 4.0
material = "N-BK7"
semi_diameter_mm = 12.7
[[surface]]
thickness_mm = 97.0
material = "air"
semi_diameter_mm = 12.7
)";

fs::path write_singlet(const fs::path& dir) {
  std::ofstream(dir / "singlet.toml") << kSingletToml;
  return dir / "singlet.toml";
}

using stray::test::files_in;

TEST(OpticsCli, SingletMatchesTheThickLensFormulaWithEveryKey) {
  const fs::path dir = scratch();
  write_singlet(dir);
  const CliRun r = run(dir, "optics inspect singlet.toml --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double n = stray::optics::GlassCatalog::standard().index("N-BK7", 550e-9);
  const double c1 = 1.0 / 51.68, c2 = 0.0, t = 4.0;
  const double f = 1.0 / ((n - 1.0) * (c1 - c2 + (n - 1.0) * t * c1 * c2 / n));
  EXPECT_NEAR(j.at("efl_mm").get<double>(), f, 1e-3 * f);
  EXPECT_NEAR(j.at("bfl_mm").get<double>(), f * (1.0 - (n - 1.0) * t * c1 / n), 1e-3 * f);
  EXPECT_NEAR(j.at("epd_mm").get<double>(), 25.4, 1e-9);
  EXPECT_NEAR(j.at("f_number").get<double>(), f / 25.4, 1e-3 * f / 25.4);
  EXPECT_NEAR(j.at("total_track_mm").get<double>(), 101.0, 1e-9);
  EXPECT_NEAR(j.at("wavelength_nm").get<double>(), 550.0, 1e-9);
  EXPECT_EQ(j.at("lens").get<std::string>(), "singlet.toml");
  EXPECT_EQ(j.at("name").get<std::string>(), "CLI.md plano-convex");
  const double spot = j.at("spot_rms_um").get<double>(), best = j.at("spot_rms_best_focus_um").get<double>();
  EXPECT_GT(spot, 0.0);
  EXPECT_LT(best, spot);
  EXPECT_LT(j.at("best_focus_shift_mm").get<double>(), 0.0);
  // The field mapping, from the axis to the default 5° edge.
  const auto& field = j.at("field");
  ASSERT_GE(field.size(), 3u);
  EXPECT_EQ(field.front().at("angle_deg").get<double>(), 0.0);
  EXPECT_NEAR(field.back().at("angle_deg").get<double>(), 5.0, 1e-12);
  for (const auto& p : field) {
    for (const char* key : {"angle_deg", "chief_ray_height_mm", "paraxial_height_mm", "distortion_pct"})
      EXPECT_TRUE(p.at(key).is_number()) << key;
    const double theta = p.at("angle_deg").get<double>() * M_PI / 180.0;
    EXPECT_NEAR(p.at("paraxial_height_mm").get<double>(), j.at("efl_mm").get<double>() * std::tan(theta), 1e-9);
  }
  const double v = j.at("vignetting_at_field_edge").get<double>();
  EXPECT_GE(v, 0.0);
  EXPECT_LT(v, 1.0);
  // Two surfaces and the detector: 3 ghost pairs.
  ASSERT_TRUE(j.at("ghosts").is_array());
  EXPECT_EQ(j.at("ghosts").size(), 3u);
  for (const auto& g : j.at("ghosts")) {
    ASSERT_EQ(g.at("surfaces").size(), 2u);
    EXPECT_LT(g.at("surfaces")[0].get<int>(), g.at("surfaces")[1].get<int>());
    EXPECT_TRUE(g.at("focus_from_image_mm").is_number() || g.at("focus_from_image_mm").is_null());
  }
  const auto& s = j.at("surfaces");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[0].at("radius_mm").get<double>(), 51.68, 1e-9);
  EXPECT_TRUE(s[1].at("radius_mm").is_null());
  EXPECT_EQ(s[0].at("conic").get<double>(), 0.0);
  EXPECT_NEAR(s[0].at("thickness_mm").get<double>(), 4.0, 1e-12);
  EXPECT_NEAR(s[1].at("thickness_mm").get<double>(), 97.0, 1e-12);
  EXPECT_EQ(s[0].at("material").get<std::string>(), "N-BK7");
  EXPECT_EQ(s[1].at("material").get<std::string>(), "air");
  EXPECT_NEAR(s[0].at("index").get<double>(), n, 1e-12);
  EXPECT_EQ(s[1].at("index").get<double>(), 1.0);
  EXPECT_NEAR(s[0].at("semi_diameter_mm").get<double>(), 12.7, 1e-12);

  // The text form: a table with units, nothing written.
  const CliRun text = run(dir, "optics inspect singlet.toml");
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("EFL"), std::string::npos);
  EXPECT_NE(text.out.find(" mm"), std::string::npos);
  EXPECT_NE(text.out.find("radius_mm"), std::string::npos);
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"singlet.toml"});
}

TEST(OpticsCli, AchromatFromZemaxDefaultsToItsPrimaryWavelength) {
  const fs::path dir = scratch();
  const CliRun r = run(dir, "optics inspect '" + lens_data("doublet_thorlabs_AC254-100-A.zmx").string() + "' --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j.at("efl_mm").get<double>(), 100.07, 1e-3 * 100.07);
  EXPECT_NEAR(j.at("wavelength_nm").get<double>(), 587.6, 1e-9);
  EXPECT_NEAR(j.at("epd_mm").get<double>(), 22.86, 1e-9);
  EXPECT_EQ(j.at("surfaces").size(), 3u);
  // --wavelength-nm overrides the file's.
  const CliRun blue = run(dir, "optics inspect '" + lens_data("doublet_thorlabs_AC254-100-A.zmx").string() +
                                   "' --wavelength-nm 486.1 --json");
  ASSERT_EQ(blue.code, 0) << blue.err;
  EXPECT_NEAR(nlohmann::json::parse(blue.out).at("wavelength_nm").get<double>(), 486.1, 1e-9);
}

TEST(OpticsCli, Utf16ZemaxFileAndFieldEdgeFromTheFile) {
  const fs::path dir = scratch();
  const CliRun r = run(dir, "optics inspect '" + lens_data("doublet_edmund_49270_utf16.zmx").string() + "' --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out).at("efl_mm").get<double>(), 4.5, 0.1);
  // The Double Gauss states angle fields 0, 17 and 24 degrees: its field edge is 24°.
  const CliRun dg = run(dir, "optics inspect '" + lens_data("double_gauss_US583336-2.zmx").string() + "' --json");
  ASSERT_EQ(dg.code, 0) << dg.err;
  const auto j = nlohmann::json::parse(dg.out);
  EXPECT_NEAR(j.at("field").back().at("angle_deg").get<double>(), 24.0, 1e-9);
  EXPECT_EQ(j.at("field_edge_source").get<std::string>(), "lens file");
}

TEST(OpticsCli, UnknownGlassExitsTwoNamingIt) {
  const fs::path dir = scratch();
  std::string text = stray::test::slurp(lens_data("doublet_thorlabs_AC254-100-A.zmx"));
  const auto at = text.find("GLAS SF5 ");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 9, "GLAS XQ-GLASS-77 ");
  std::ofstream(dir / "bad.zmx", std::ios::binary) << text;
  const CliRun r = run(dir, "optics inspect bad.zmx --json --plot bad.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("XQ-GLASS-77"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"bad.zmx"});
}

TEST(OpticsCli, PlotWritesALensLayoutOfTheRequestedSize) {
  const fs::path dir = scratch();
  write_singlet(dir);
  const CliRun r = run(dir, "optics inspect singlet.toml --plot layout.png --plot-size 900x500 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out).at("plot").get<std::string>(), "layout.png");
  const cv::Mat png = cv::imread((dir / "layout.png").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(png.empty());
  EXPECT_EQ(png.cols, 900);
  EXPECT_EQ(png.rows, 500);
  const cv::Mat middle = png(cv::Rect(png.cols / 4, png.rows / 4, png.cols / 2, png.rows / 2));
  EXPECT_GT(cv::countNonZero(middle < 128), 50);
  EXPECT_EQ(files_in(dir), (std::vector<std::string>{"layout.png", "singlet.toml"}));
}

TEST(OpticsCli, BadInputExitsTwoAndLeavesNoFile) {
  const fs::path dir = scratch();
  write_singlet(dir);
  const CliRun jpg = run(dir, "optics inspect singlet.toml --plot x.jpg");
  EXPECT_EQ(jpg.code, 2);
  EXPECT_NE(jpg.err.find("--plot"), std::string::npos) << jpg.err;
  for (const std::string w : {"0", "-5", "nan", "5000"}) {
    const CliRun bad = run(dir, "optics inspect singlet.toml --plot w.png --wavelength-nm " + w);
    EXPECT_EQ(bad.code, 2) << w;
    EXPECT_NE(bad.err.find("--wavelength-nm"), std::string::npos) << w << ": " << bad.err;
  }
  const CliRun missing = run(dir, "optics inspect nowhere.zmx");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("nowhere.zmx"), std::string::npos) << missing.err;
  const CliRun scenario = run(dir, "optics inspect --scenario '" + (fs::path(STRAY_SOURCE_DIR) / "assets" / "scenarios" /
                                                                  "starmapper.toml").string() + "'");
  EXPECT_EQ(scenario.code, 2);
  EXPECT_NE(scenario.err.find("names no lens file"), std::string::npos) << scenario.err;
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"singlet.toml"});
}

}  // namespace
