// Plot images: written files, their sizes, where series land, and a golden picture.
// Expected: render(size) returns exactly that size; write_png writes a PNG that cv::imread reads
// back pixel for pixel (PNG is lossless); write_float_tiff keeps every 32-bit float value;
// a point of a series is drawn in its colour at the pixel the axis map gives; a fixed small figure
// matches the committed golden image within a mean absolute difference of 1 grey level (fonts and
// anti-aliasing are deterministic in OpenCV; the tolerance absorbs a future library's rounding).
//
// Refresh the golden image after an intended change of the drawing:
//   STRAY_UPDATE_GOLDEN=1 ./build/tests/stray_tests_plot --gtest_filter='PlotImage.Golden*'
// then look at tests/plot/golden/plot_small.png and commit it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <unistd.h>

#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "plot/figure.h"
#include "plot/image_io.h"
#include "plot/presets.h"

namespace stray::plot {
namespace {
namespace fs = std::filesystem;

fs::path temp_dir() {
  const fs::path dir = fs::temp_directory_path() / ("stray_plot_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

Figure small_figure() {
  // A PST-like curve with error bars (some clipped at the axis minimum), a marker line, a legend.
  PstPlot p;
  p.title = "PST";
  PstPlotCurve c;
  c.label = "total";
  for (int i = 0; i <= 8; ++i) {
    c.theta_deg.push_back(10.0 * i);
    c.pst.push_back(std::pow(10.0, -i));
    c.pst_err.push_back(i < 6 ? 0.3 * std::pow(10.0, -i) : 2.0 * std::pow(10.0, -i));
  }
  p.curves.push_back(c);
  p.field_edge_deg = 20;
  return pst_figure(p);
}

TEST(PlotImage, RenderHasTheStatedSize) {
  for (const cv::Size size : {cv::Size(1000, 650), cv::Size(640, 480), cv::Size(1600, 900)}) {
    const cv::Mat img = small_figure().render(size);
    EXPECT_EQ(img.size(), size);
    EXPECT_EQ(img.type(), CV_8UC3);
  }
}

TEST(PlotImage, PngIsWrittenAndReadBack) {
  const fs::path path = temp_dir() / "pst.png";
  const cv::Mat img = small_figure().render({800, 500});
  write_png(img, path.string());
  const cv::Mat back = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(back.cols, 800);
  EXPECT_EQ(back.rows, 500);
  EXPECT_EQ(cv::norm(img, back, cv::NORM_INF), 0.0);
  fs::remove_all(path.parent_path());
}

TEST(PlotImage, FloatTiffKeepsEveryValue) {
  const fs::path path = temp_dir() / "map.tiff";
  cv::Mat1f raster(37, 53);
  for (int r = 0; r < raster.rows; ++r)
    for (int c = 0; c < raster.cols; ++c) raster(r, c) = static_cast<float>(1e-9 * (r * 53 + c) + 1e-12 * c);
  write_float_tiff(raster, path.string());
  const cv::Mat back = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_32FC1);
  ASSERT_EQ(back.size(), raster.size());
  EXPECT_EQ(cv::norm(raster, back, cv::NORM_INF), 0.0);
  fs::remove_all(path.parent_path());
}

TEST(PlotImage, WriteErrorsNameThePath) {
  const cv::Mat img(10, 10, CV_8UC3, cv::Scalar(255, 255, 255));
  try {
    write_png(img, "/nonexistent_dir_for_stray/x.png");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir_for_stray/x.png"), std::string::npos);
  }
  EXPECT_THROW(write_png(img, "plot.jpg"), InputError);
  EXPECT_THROW(write_float_tiff(cv::Mat1f(2, 2, 0.f), "map.png"), InputError);
}

TEST(PlotImage, SeriesPointIsDrawnWhereTheAxisMapSays) {
  // One red square marker at (30, 1e-3) on a log axis: the pixel the frame's maps give is red.
  Figure fig;
  Axes& ax = fig.axes();
  ax.x = {"x"};
  ax.y = {"y", AxisScale::log10};
  ax.x.min = 0;
  ax.x.max = 100;
  ax.y.min = 1e-6;
  ax.y.max = 1;
  Series& s = ax.add_series("", {30.0}, {1e-3});
  s.marker = Marker::square;
  s.colour = cv::Scalar(0, 0, 255);
  const cv::Size size(600, 400);
  const cv::Mat img = fig.render(size);
  const AxesFrame f = fig.frames(size).front();
  const cv::Point at(cvRound(f.x.to_pixel(30)), cvRound(f.y.to_pixel(1e-3)));
  EXPECT_NEAR(f.y.to_pixel(1e-3), f.plot_px.y + f.plot_px.height * 0.5, 1.0);  // mid-decade of 6
  EXPECT_EQ(img.at<cv::Vec3b>(at), cv::Vec3b(0, 0, 255));
}

// Mean absolute difference (grey levels, over all channels) and the fraction of pixels that
// differ by more than 40 levels in some channel.
struct ImageDistance {
  double mad = 0, changed_fraction = 0;
};
ImageDistance distance(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  const cv::Scalar mean = cv::mean(diff);
  std::vector<cv::Mat> ch;
  cv::split(diff, ch);
  cv::Mat big = (ch[0] > 40) | (ch[1] > 40) | (ch[2] > 40);
  return {(mean[0] + mean[1] + mean[2]) / 3, cv::countNonZero(big) / double(a.total())};
}

TEST(PlotImage, GoldenSmallFigure) {
  const cv::Mat img = small_figure().render({360, 240});
  const fs::path golden = fs::path(STRAY_SOURCE_DIR) / "tests/plot/golden/plot_small.png";
  if (std::getenv("STRAY_UPDATE_GOLDEN")) {
    write_png(img, golden.string());
    GTEST_SKIP() << "golden image rewritten: " << golden;
  }
  const cv::Mat ref = cv::imread(golden.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(ref.empty()) << "missing " << golden;
  ASSERT_EQ(ref.size(), img.size());
  // Tolerances: 0.2 grey levels on average and 0.2 % of pixels changed by more than 40 levels.
  const ImageDistance d = distance(img, ref);
  EXPECT_LT(d.mad, 0.2) << "mean absolute difference " << d.mad << " grey levels";
  EXPECT_LT(d.changed_fraction, 0.002);
  // The comparison can fail: the same figure without its marker line and with other markers.
  Figure changed = small_figure();
  changed.axes().marker_lines.clear();
  changed.axes().series.front().marker = Marker::square;
  const ImageDistance c = distance(changed.render({360, 240}), ref);
  RecordProperty("changed_mad", std::to_string(c.mad));
  EXPECT_GT(c.mad, 0.2);
  EXPECT_GT(c.changed_fraction, 0.002);
}

}  // namespace
}  // namespace stray::plot
