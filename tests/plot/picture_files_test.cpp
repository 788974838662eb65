// The calibrated focal-map triple written by plot/picture_files.h: PNG (false colour), 32-bit float
// TIFF (the raw W/m² raster) and JSON sidecar. Expected: the sidecar's integral_w equals
// Σ E·A_pixel of the raster, which for one Gaussian star image of power P is P (exact per-pixel
// integrals, spot well inside); reading the TIFF + sidecar back reproduces the raster bit for bit
// and its extent; bad sizes and bad sidecars are InputErrors naming the flag or file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "core/units.h"
#include "plot/picture_files.h"

namespace stray::plot {
namespace {
namespace fs = std::filesystem;

fs::path scratch() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::temp_directory_path() / (std::string("stray_plot_output_") + info->name() + "_" +
                                                  std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

TEST(PlotOutput, FocalMapTripleIsCalibrated) {
  const fs::path dir = scratch();
  plot::FocalRaster r = plot::FocalRaster::zeros(120, 90, 6e-3, 4.5e-3);
  const double power_w = 3.7e-10;
  r.add_gaussian_spot(0.4e-3, -0.3e-3, 0.06e-3, power_w);
  plot::FocalMapStyle style;
  style.title = "one star";
  style.focal_length_m = 0.06;
  const auto k = write_focal_map(dir / "star.png", r, style, {700, 560});

  const cv::Mat png = cv::imread((dir / "star.png").string());
  ASSERT_FALSE(png.empty());
  EXPECT_EQ(png.size(), cv::Size(700, 560));
  std::ifstream in(dir / "star.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["units"], "W/m^2");
  EXPECT_EQ(j["cols"], 120);
  EXPECT_EQ(j["rows"], 90);
  EXPECT_NEAR(j["pixel_width_mm"].get<double>(), 0.05, 1e-12);
  EXPECT_NEAR(j["integral_w"].get<double>(), power_w, 1e-6 * power_w);
  EXPECT_NEAR(j["focal_length_mm"].get<double>(), 60.0, 1e-9);
  EXPECT_DOUBLE_EQ(j["integral_w"].get<double>(), k.integral_w);

  double f = 0;
  const plot::FocalRaster back = raster_from_files(dir / "star.tiff", dir / "star.json", &f);
  EXPECT_NEAR(f, 0.06, 1e-12);
  EXPECT_EQ(cv::norm(back.irradiance_w_m2, r.irradiance_w_m2, cv::NORM_INF), 0.0);
  EXPECT_NEAR(back.x_min_m, r.x_min_m, 1e-15);
  EXPECT_NEAR(back.y_max_m, r.y_max_m, 1e-15);
  EXPECT_NEAR(back.integral_w(), power_w, 1e-6 * power_w);
  // No temporary file is left beside the outputs.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 3);
  fs::remove_all(dir);
}

TEST(PlotOutput, BadInputsNameTheirSource) {
  EXPECT_EQ(parse_plot_size("1000x650", "--plot-size"), cv::Size(1000, 650));
  try {
    parse_plot_size("1000by650", "--plot-size");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--plot-size"), std::string::npos);
  }
  EXPECT_THROW(parse_plot_size("50x50", "--size"), InputError);
  const fs::path dir = scratch();
  { std::ofstream(dir / "bad.json") << "{\"units\": \"W/m^2\", \"extent_mm\": [1, 0, 0, 1]}"; }
  double f = 0;
  try {
    raster_from_files(dir / "bad.tiff", dir / "bad.json", &f);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("extent_mm"), std::string::npos);
  }
  EXPECT_THROW(write_png_atomically(dir / "x.jpg", cv::Mat(10, 10, CV_8UC3)), InputError);
  EXPECT_FALSE(fs::exists(dir / "x.jpg"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace stray::plot
