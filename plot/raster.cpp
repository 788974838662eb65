#include "plot/raster.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/error.h"
#include "core/units.h"

namespace stray::plot {

FocalRaster FocalRaster::zeros(int cols, int rows, double width_m, double height_m) {
  if (cols < 1 || rows < 1 || !(width_m > 0) || !(height_m > 0) || !std::isfinite(width_m) ||
      !std::isfinite(height_m))
    throw_input_error("focal raster: need at least 1×1 pixels and a positive size (got {}×{} px, {}×{} m)", cols,
                      rows, width_m, height_m);
  FocalRaster r;
  r.irradiance_w_m2 = cv::Mat1f::zeros(rows, cols);
  r.x_min_m = -width_m / 2;
  r.x_max_m = width_m / 2;
  r.y_min_m = -height_m / 2;
  r.y_max_m = height_m / 2;
  return r;
}

cv::Point2d FocalRaster::pixel_centre_m(int col, int row) const {
  return {x_min_m + (col + 0.5) * pixel_width_m(), y_max_m - (row + 0.5) * pixel_height_m()};
}

std::optional<cv::Point> FocalRaster::pixel_at(double x_m, double y_m) const {
  if (!(x_m >= x_min_m && x_m < x_max_m && y_m > y_min_m && y_m <= y_max_m)) return std::nullopt;
  const int col = std::min(cols() - 1, static_cast<int>((x_m - x_min_m) / pixel_width_m()));
  const int row = std::min(rows() - 1, static_cast<int>((y_max_m - y_m) / pixel_height_m()));
  return cv::Point(col, row);
}

bool FocalRaster::add_power(double x_m, double y_m, double power_w) {
  const auto p = pixel_at(x_m, y_m);
  if (!p) return false;
  irradiance_w_m2(p->y, p->x) += static_cast<float>(power_w / pixel_area_m2());
  return true;
}

double FocalRaster::add_gaussian_spot(double x0, double y0, double sigma_m, double power_w) {
  STRAY_CHECK(sigma_m > 0);
  // Fraction of the Gaussian in each pixel column / row: differences of the normal CDF at the edges.
  auto cdf = [&](double t, double mu) { return 0.5 * std::erfc(-(t - mu) / (sigma_m * std::sqrt(2.0))); };
  // Pixels beyond 8σ get nothing: the Gaussian tail there is below 1e-15 of the power.
  std::vector<double> fx(static_cast<std::size_t>(cols()), 0.0), fy(static_cast<std::size_t>(rows()), 0.0);
  const double reach = 8 * sigma_m;
  for (int c = 0; c < cols(); ++c) {
    const double a = x_min_m + c * pixel_width_m(), b = a + pixel_width_m();
    if (b > x0 - reach && a < x0 + reach) fx[c] = cdf(b, x0) - cdf(a, x0);
  }
  for (int r = 0; r < rows(); ++r) {  // row r spans y from y_max - (r+1)·h to y_max - r·h
    const double top = y_max_m - r * pixel_height_m(), bottom = top - pixel_height_m();
    if (top > y0 - reach && bottom < y0 + reach) fy[r] = cdf(top, y0) - cdf(bottom, y0);
  }
  const double to_irradiance = power_w / pixel_area_m2();
  double added = 0;
  for (int r = 0; r < rows(); ++r) {
    if (fy[r] <= 0) continue;
    for (int c = 0; c < cols(); ++c) {
      const double frac = fx[c] * fy[r];
      if (frac <= 0) continue;
      irradiance_w_m2(r, c) += static_cast<float>(frac * to_irradiance);
      added += frac * power_w;
    }
  }
  return added;
}

double FocalRaster::add_disk_spot(double x0, double y0, double radius_m, double power_w) {
  STRAY_CHECK(radius_m > 0);
  constexpr int kSub = 16;
  const double pw = pixel_width_m(), ph = pixel_height_m();
  const int c0 = std::max(0, static_cast<int>(std::floor((x0 - radius_m - x_min_m) / pw)));
  const int c1 = std::min(cols() - 1, static_cast<int>(std::floor((x0 + radius_m - x_min_m) / pw)));
  const int r0 = std::max(0, static_cast<int>(std::floor((y_max_m - (y0 + radius_m)) / ph)));
  const int r1 = std::min(rows() - 1, static_cast<int>(std::floor((y_max_m - (y0 - radius_m)) / ph)));
  std::vector<std::pair<cv::Point, double>> covered;  // (col,row), covered fraction of the pixel
  double total = 0;
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) {
      int n = 0;
      for (int i = 0; i < kSub; ++i)
        for (int j = 0; j < kSub; ++j) {
          const double x = x_min_m + (c + (j + 0.5) / kSub) * pw, y = y_max_m - (r + (i + 0.5) / kSub) * ph;
          n += (x - x0) * (x - x0) + (y - y0) * (y - y0) <= radius_m * radius_m;
        }
      if (n == 0) continue;
      const double frac = static_cast<double>(n) / (kSub * kSub);
      covered.emplace_back(cv::Point(c, r), frac);
      total += frac;
    }
  if (covered.empty()) return 0.0;
  // Sub-sampled areas summed to the disk's: renormalise to πr² (a disk wholly inside the raster
  // then carries exactly its power); an edge-clipped disk keeps the sampled share.
  const double disk_px = kPi * radius_m * radius_m / (pw * ph);
  const bool inside = x0 - radius_m >= x_min_m && x0 + radius_m <= x_max_m && y0 - radius_m >= y_min_m &&
                      y0 + radius_m <= y_max_m;
  const double scale = inside ? disk_px / total : 1.0;
  const double irradiance = power_w / (kPi * radius_m * radius_m);
  double added = 0;
  for (const auto& [p, frac] : covered) {
    irradiance_w_m2(p.y, p.x) += static_cast<float>(irradiance * frac * scale);
    added += irradiance * frac * scale * pw * ph;
  }
  return added;
}

double FocalRaster::integral_w() const {
  double sum = 0;  // in double: a float accumulation would lose ~1e-4 on large rasters
  for (int r = 0; r < rows(); ++r)
    for (int c = 0; c < cols(); ++c) sum += irradiance_w_m2(r, c);
  return sum * pixel_area_m2();
}

FocalRasterCalibration calibration_of(const FocalRaster& raster, double focal_length_m) {
  FocalRasterCalibration k;
  k.cols = raster.cols();
  k.rows = raster.rows();
  k.pixel_width_m = raster.pixel_width_m();
  k.pixel_height_m = raster.pixel_height_m();
  k.pixel_area_m2 = raster.pixel_area_m2();
  k.x_min_m = raster.x_min_m;
  k.x_max_m = raster.x_max_m;
  k.y_min_m = raster.y_min_m;
  k.y_max_m = raster.y_max_m;
  k.focal_length_m = focal_length_m;
  k.integral_w = raster.integral_w();
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (int r = 0; r < raster.rows(); ++r)
    for (int c = 0; c < raster.cols(); ++c) {
      const double v = raster.irradiance_w_m2(r, c);
      if (v > 0) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      } else {
        ++k.zero_pixels;
      }
    }
  k.min_positive_w_m2 = std::isfinite(lo) ? lo : 0.0;
  k.max_w_m2 = hi;
  return k;
}

}  // namespace stray::plot
