// Colour scales of false-colour maps. Expected: a map whose positive pixels all share one value
// (a star spot inside a single pixel) still gets a usable colour bar — one decade ending at that
// value on a log scale, ±10 % on a linear one — and its figure renders instead of aborting; a
// map with several values keeps exactly its data range.
#include "plot/colour.h"

#include <gtest/gtest.h>

#include "plot/maps.h"
#include "plot/raster.h"

namespace stray::plot {
namespace {

TEST(PlotColour, SingleValueGetsADecadeOnLogAndTenPercentOnLinear) {
  cv::Mat1f values(4, 4, 0.0f);
  values(1, 2) = 2.5f;
  const ColorScale log_scale = data_colour_scale(values, true);
  EXPECT_FALSE(log_scale.empty);
  EXPECT_DOUBLE_EQ(log_scale.max, 2.5);
  EXPECT_DOUBLE_EQ(log_scale.min, 0.25);
  cv::Mat1f flat(3, 3, 4.0f);
  const ColorScale lin = data_colour_scale(flat, false);
  EXPECT_DOUBLE_EQ(lin.min, 3.6);
  EXPECT_DOUBLE_EQ(lin.max, 4.4);
}

TEST(PlotColour, SeveralValuesKeepTheDataRange) {
  cv::Mat1f values(2, 2, 0.0f);
  values(0, 0) = 1e-6f;
  values(1, 1) = 3e-3f;
  const ColorScale s = data_colour_scale(values, true);
  EXPECT_DOUBLE_EQ(s.min, static_cast<double>(1e-6f));
  EXPECT_DOUBLE_EQ(s.max, static_cast<double>(3e-3f));
}

TEST(PlotColour, SinglePixelSpotMapRenders) {
  FocalRaster raster = FocalRaster::zeros(32, 32, 0.01, 0.01);
  raster.add_power(0.0, 0.0, 1e-3);
  FocalMapStyle style;
  style.title = "single-pixel spot";
  style.focal_length_m = 0.1;
  const cv::Mat image = focal_map_figure(raster, style).render();
  EXPECT_FALSE(image.empty());
}

}  // namespace
}  // namespace stray::plot
