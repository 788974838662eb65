// Calibrated focal-plane rasters and their false-colour maps (plot/raster.h, plot/maps.h).
// Expected physics: a raster holds irradiance E (W/m²) per pixel, so its power is Σ E·A_pixel.
//  - a Gaussian spot of total power P rasterised with exact per-pixel integrals (differences of the
//    normal CDF) gives Σ E·A = P to float rounding when the spot lies well inside the raster
//    (the tail beyond 6σ is below 1e-9 of P), and the fraction ½ when centred on the edge;
//  - tallied rays: each add_power(x, y, P) adds P/A to one pixel, so the integral is Σ P;
//  - the colour bar of the map spans exactly [min positive pixel, max pixel] unless a range is given.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/random.h"
#include "core/units.h"
#include "geometry/focal_mask.h"
#include "plot/maps.h"
#include "plot/mask_outline.h"
#include "plot/raster.h"

namespace stray::plot {
namespace {

TEST(PlotRaster, PixelGeometryAndOrientation) {
  // 40 × 20 pixels over 8 mm × 4 mm: 0.2 mm pixels; row 0 is the top (+y), column 0 the left (−x).
  const FocalRaster r = FocalRaster::zeros(40, 20, 8e-3, 4e-3);
  EXPECT_DOUBLE_EQ(r.pixel_width_m(), 2e-4);
  EXPECT_DOUBLE_EQ(r.pixel_height_m(), 2e-4);
  EXPECT_NEAR(r.pixel_area_m2(), 4e-8, 1e-20);
  const cv::Point2d c = r.pixel_centre_m(0, 0);
  EXPECT_NEAR(c.x, -4e-3 + 1e-4, 1e-15);
  EXPECT_NEAR(c.y, 2e-3 - 1e-4, 1e-15);
  EXPECT_EQ(r.pixel_at(-3.95e-3, 1.95e-3), cv::Point(0, 0));
  EXPECT_EQ(r.pixel_at(3.95e-3, -1.95e-3), cv::Point(39, 19));
  EXPECT_FALSE(r.pixel_at(4.1e-3, 0).has_value());
  EXPECT_THROW(FocalRaster::zeros(0, 10, 1e-3, 1e-3), InputError);
}

TEST(PlotRaster, GaussianSpotIntegralEqualsItsPower) {
  // P = 2.5e-9 W, σ = 0.05 mm, centred off-grid inside a 10 mm × 10 mm, 200 × 200 raster.
  FocalRaster r = FocalRaster::zeros(200, 200, 10e-3, 10e-3);
  const double power_w = 2.5e-9;
  const double added = r.add_gaussian_spot(0.73e-3, -1.21e-3, 0.05e-3, power_w);
  EXPECT_NEAR(added, power_w, 1e-9 * power_w);
  EXPECT_NEAR(r.integral_w(), power_w, 1e-6 * power_w);  // float pixels: ~1e-7 relative
  EXPECT_NEAR(calibration_of(r, 0.06).integral_w, power_w, 1e-6 * power_w);
  // Centred on the right edge: half of the spot falls off the raster and is dropped.
  FocalRaster edge = FocalRaster::zeros(200, 200, 10e-3, 10e-3);
  edge.add_gaussian_spot(5e-3, 0.0, 0.2e-3, power_w);
  EXPECT_NEAR(edge.integral_w(), 0.5 * power_w, 1e-6 * power_w);
}

TEST(PlotRaster, TalliedRayPowerIsConserved) {
  // 10 000 rays of random power at random landing points: the map's integral is their total.
  FocalRaster r = FocalRaster::zeros(64, 48, 6.4e-3, 4.8e-3);
  Rng rng(7, 0, 0);
  double total = 0;
  int inside = 0;
  for (int i = 0; i < 10000; ++i) {
    const double x = (rng.uniform() - 0.5) * 7e-3, y = (rng.uniform() - 0.5) * 5e-3, p = 1e-12 * rng.uniform();
    if (r.add_power(x, y, p)) {
      total += p;
      ++inside;
    }
  }
  EXPECT_GT(inside, 8000);
  EXPECT_LT(inside, 10000);  // some rays miss the raster and are not counted
  EXPECT_NEAR(r.integral_w(), total, 1e-5 * total);
}

TEST(PlotRaster, CalibrationStatesRangeAndZeros) {
  FocalRaster r = FocalRaster::zeros(4, 3, 4e-3, 3e-3);
  r.irradiance_w_m2(0, 0) = 3e-9f;
  r.irradiance_w_m2(1, 2) = 7e-5f;
  r.irradiance_w_m2(2, 3) = 2e-7f;
  const FocalRasterCalibration k = calibration_of(r, 0.05);
  EXPECT_EQ(k.cols, 4);
  EXPECT_EQ(k.rows, 3);
  EXPECT_EQ(k.zero_pixels, 9);
  EXPECT_DOUBLE_EQ(k.min_positive_w_m2, double(3e-9f));
  EXPECT_DOUBLE_EQ(k.max_w_m2, double(7e-5f));
  EXPECT_NEAR(k.integral_w, (double(3e-9f) + double(7e-5f) + double(2e-7f)) * 1e-6, 1e-18);
  EXPECT_EQ(k.units, "W/m^2");
}

TEST(PlotRaster, ColourBarRangeEqualsTheDataRange) {
  // A map with zeros and values from 4.2e-10 to 3.3e-5: the log colour bar spans exactly that.
  FocalRaster r = FocalRaster::zeros(50, 40, 5e-3, 4e-3);
  r.irradiance_w_m2(10, 10) = 4.2e-10f;
  r.irradiance_w_m2(20, 30) = 3.3e-5f;
  r.irradiance_w_m2(5, 7) = 1e-7f;
  FocalMapStyle style;
  style.title = "test";
  const Figure fig = focal_map_figure(r, style);
  ASSERT_TRUE(fig.axes().colour_bar.has_value());
  const ColorScale& s = fig.axes().colour_bar->scale;
  EXPECT_TRUE(s.log);
  EXPECT_EQ(s.min, double(4.2e-10f));
  EXPECT_EQ(s.max, double(3.3e-5f));
  EXPECT_TRUE(fig.axes().colour_bar->show_floor);  // zero pixels exist: the floor swatch is shown
  // The extreme pixels get the end colours of the map; zeros the stated floor colour.
  const cv::Mat img = colourize(r.irradiance_w_m2, s);
  EXPECT_EQ(img.at<cv::Vec3b>(10, 10), s.colour(s.min));
  EXPECT_EQ(img.at<cv::Vec3b>(20, 30), s.colour(s.max));
  EXPECT_EQ(img.at<cv::Vec3b>(0, 0), cv::Vec3b(70, 70, 70));
  EXPECT_DOUBLE_EQ(s.fraction(s.min), 0.0);
  EXPECT_DOUBLE_EQ(s.fraction(s.max), 1.0);
  EXPECT_NEAR(s.fraction(std::sqrt(s.min * s.max)), 0.5, 1e-6);  // geometric mean mid-scale
  // A given range is used as is.
  style.range_w_m2 = std::make_pair(1e-9, 1e-6);
  const Figure given = focal_map_figure(r, style);
  EXPECT_EQ(given.axes().colour_bar->scale.min, 1e-9);
  EXPECT_EQ(given.axes().colour_bar->scale.max, 1e-6);
  style.range_w_m2 = std::make_pair(0.0, 1e-6);  // not positive: a log range cannot start at 0
  EXPECT_THROW(focal_map_figure(r, style), InputError);
}

TEST(PlotRaster, AllZeroMapIsStatedNotInvented) {
  const FocalRaster r = FocalRaster::zeros(8, 8, 1e-3, 1e-3);
  const ColorScale s = data_colour_scale(r.irradiance_w_m2, true);
  EXPECT_TRUE(s.empty);
  EXPECT_EQ(colourize(r.irradiance_w_m2, s).at<cv::Vec3b>(3, 3), cv::Vec3b(70, 70, 70));
}

TEST(PlotRaster, NSlitOutlineBoundsTheTransmittingArea) {
  // Design N-slit (η = 6°, a = 3°, B = 0.54 deg²) at f = 60 mm. Each outline polygon is a piece
  // of the mask: points just inside an edge (toward the polygon centroid) transmit, points just
  // outside the straight slits do not; the polygon areas add up to FocalMask::area_m2.
  const double eta = deg_to_rad(6), a = deg_to_rad(3);
  const geometry::NSlitShape shape{eta, a, geometry::nslit_width_from_solid_angle(0.54 * kDegToRad * kDegToRad, eta, a)};
  const auto mask = geometry::FocalMask::nslit(shape, 0.06);
  const auto polys = mask_outline_m(mask);
  ASSERT_EQ(polys.size(), 3u);
  double area = 0;
  for (const auto& poly : polys) {
    std::vector<cv::Point2f> pf;
    cv::Point2d centroid(0, 0);
    for (const auto& p : poly) {
      pf.emplace_back(static_cast<float>(p.x * 1e3), static_cast<float>(p.y * 1e3));  // mm for float precision
      centroid += p / static_cast<double>(poly.size());
    }
    area += cv::contourArea(pf) * 1e-6;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const cv::Point2d mid = (poly[i] + poly[(i + 1) % poly.size()]) / 2.0;
      const cv::Point2d in = mid + (centroid - mid) * 0.02;
      EXPECT_TRUE(mask.transmits(in.x, in.y)) << "edge " << i;
    }
  }
  EXPECT_NEAR(area, mask.area_m2(), 1e-4 * mask.area_m2());
  const double off = mask.slit_offset_m(), hw = mask.slit_width_m() / 2;
  EXPECT_FALSE(mask.transmits(off + 1.05 * hw, 0.0));
  EXPECT_FALSE(mask.transmits(off, mask.slit_half_length_m() * 1.01));
}

}  // namespace
}  // namespace stray::plot
