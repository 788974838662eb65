// End-to-end runs of `stray render` (docs/cli.md): a saved calibrated map (float TIFF + JSON sidecar)
// drawn as a PNG of the stated size with the N-slit overlay; --json reports the map's integral
// (Σ E·A_pixel = the star's power P, exact per-pixel Gaussian integrals) and a colour range equal
// to the data range of the positive pixels; bad input exits 2 naming the flag/file, with no image.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli/cli_run.h"
#include "plot/picture_files.h"

namespace {
using stray::test::CliRun;
namespace fs = std::filesystem;


CliRun run(const std::string& args) { return stray::test::run_stray(args); }

fs::path scratch() { return stray::test::scratch_dir("stray_render_cli"); }

// A star image of power P on a 200 × 200 raster, saved as map.png/.tiff/.json in `dir`.
double make_map(const fs::path& dir) {
  stray::plot::FocalRaster r = stray::plot::FocalRaster::zeros(200, 200, 8e-3, 8e-3);
  const double power_w = 2e-9;
  r.add_gaussian_spot(1e-3, 0.5e-3, 0.08e-3, power_w);
  stray::plot::FocalMapStyle style;
  style.focal_length_m = 0.06;
  stray::plot::write_focal_map(dir / "map.png", r, style);
  return power_w;
}

TEST(RenderCli, DrawsASavedMapWithTheNSlit) {
  const fs::path dir = scratch();
  const double power_w = make_map(dir);
  const fs::path out = dir / "render.png";
  const CliRun r = run("render --map " + (dir / "map.tiff").string() + " --mask nslit --size 800x640 --title 'a star' --out " +
                    out.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["map"]["integral_w"].get<double>(), power_w, 1e-6 * power_w);
  EXPECT_EQ(j["colour_min_w_m2"].get<double>(), j["map"]["min_positive_w_m2"].get<double>());
  EXPECT_EQ(j["colour_max_w_m2"].get<double>(), j["map"]["max_w_m2"].get<double>());
  const cv::Mat png = cv::imread(out.string());
  ASSERT_FALSE(png.empty());
  EXPECT_EQ(png.size(), cv::Size(800, 640));
  fs::remove_all(dir);
}

TEST(RenderCli, BadInputExitsTwoWithoutOutput) {
  const fs::path dir = scratch();
  make_map(dir);
  const fs::path out = dir / "render.png";
  const std::string map = " --map " + (dir / "map.tiff").string() + " --out " + out.string();
  CliRun r = run("render" + map + " --size 12x9");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--size"), std::string::npos) << r.err;
  r = run("render" + map + " --range-w-m2 0,1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--range-w-m2"), std::string::npos) << r.err;
  r = run("render --map " + (dir / "none.tiff").string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("none.json"), std::string::npos) << r.err;
  r = run("render --scenario x.toml --out " + out.string());  // a missing scenario file is named
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("x.toml"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

}  // namespace
