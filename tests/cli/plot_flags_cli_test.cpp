// End-to-end runs of the `--plot FILE.png` flags of `stray pst`, `stray albedo` and `stray starmap
// slit` (issue 7): each writes a PNG that OpenCV reads back at the stated figure size (1000 × 650,
// the default of plot::Figure) and that is not blank (a white canvas with axes, curves and text
// has many non-white pixels and several distinct colours: the palette curves are not grey).
// A .jpg name is refused before any work with exit 2, naming --plot, and leaves no file behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli/cli_run.h"
#include "cli/test_obj.h"

namespace {
using stray::test::CliRun;
namespace fs = std::filesystem;


CliRun run(const std::string& args) { return stray::test::run_stray(args); }

fs::path scratch() { return stray::test::scratch_dir("stray_plot_flags_cli"); }

// An open tube (radius 28 mm, length 60 mm, 24 facets) in mm, as OBJ.
fs::path tube(const fs::path& dir) {
  const fs::path path = dir / "tube.obj";
  std::ofstream f(path);
  stray::test::write_obj_tube(f, 28, 60, 24);
  return path;
}

// The PNG exists, has the default figure size and is a drawing, not a blank canvas.
void expect_figure(const fs::path& png) {
  ASSERT_TRUE(fs::exists(png)) << png;
  const cv::Mat img = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty()) << png;
  EXPECT_EQ(img.cols, 1000);
  EXPECT_EQ(img.rows, 650);
  int non_white = 0;
  std::set<int> colours;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      if (p[0] < 250 || p[1] < 250 || p[2] < 250) ++non_white;
      if (p[0] != p[1] || p[1] != p[2]) colours.insert((p[0] >> 4) << 8 | (p[1] >> 4) << 4 | (p[2] >> 4));
    }
  EXPECT_GT(non_white, 5000) << png << ": almost blank";
  EXPECT_GT(colours.size(), 5u) << png << ": no coloured curves";
  // No temporary left beside it by the atomic writer.
  for (const auto& e : fs::directory_iterator(png.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

void expect_refused(const CliRun& r, const fs::path& bad) {
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--plot"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(bad));
}

TEST(PlotFlagsCli, PstPlot) {
  const fs::path dir = scratch();
  const std::string base = "pst --baffle " + tube(dir).string() +
                           " --material '*=lambertian:0.5' --angles 0:40:5 --rays 3000 --exclusion-deg 25 --plot ";
  const CliRun r = run(base + (dir / "pst.png").string());
  ASSERT_EQ(r.code, 0) << r.err;
  expect_figure(dir / "pst.png");
  expect_refused(run(base + (dir / "pst.jpg").string()), dir / "pst.jpg");
  fs::remove_all(dir);
}

TEST(PlotFlagsCli, AlbedoSpectrumPlot) {
  const fs::path dir = scratch();
  const std::string base = "albedo --uniform 0.3 --altitude-km 800 --elevation-deg 20 --step-deg 1 --plot ";
  const CliRun r = run(base + (dir / "spectrum.png").string());
  ASSERT_EQ(r.code, 0) << r.err;
  expect_figure(dir / "spectrum.png");
  expect_refused(run(base + (dir / "spectrum.jpg").string()), dir / "spectrum.jpg");
  fs::remove_all(dir);
}

TEST(PlotFlagsCli, AlbedoRangePlotWithPst) {
  const fs::path dir = scratch();
  const fs::path pst = dir / "pst.csv";
  {
    std::ofstream f(pst);
    f << "theta_deg,psi_deg,pst,pst_err,direct,scattered,order1,order2,order3plus\n";
    for (int t = 0; t <= 90; t += 10)
      f << t << ",0," << 1e-3 * std::pow(10.0, -t / 20.0) << "," << 1e-5 * std::pow(10.0, -t / 20.0) << ",0,0,0,0,0\n";
  }
  const std::string base = "albedo --uniform 0.3 --altitude-km 600:1000:200 --elevation-deg 0:40:10 --step-deg 1 --pst " +
                           pst.string() + " --plot ";
  const CliRun r = run(base + (dir / "irradiance.png").string());
  ASSERT_EQ(r.code, 0) << r.err;
  expect_figure(dir / "irradiance.png");
  expect_refused(run(base + (dir / "irradiance.jpg").string()), dir / "irradiance.jpg");
  fs::remove_all(dir);
}

TEST(PlotFlagsCli, SlitWaveformPlot) {
  const fs::path dir = scratch();
  const std::string base = "starmap slit --latitude-deg 1 --no-noise --plot ";
  const CliRun r = run(base + (dir / "slit.png").string());
  ASSERT_EQ(r.code, 0) << r.err;
  expect_figure(dir / "slit.png");
  expect_refused(run(base + (dir / "slit.jpg").string()), dir / "slit.jpg");
  fs::remove_all(dir);
}

}  // namespace
