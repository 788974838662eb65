#include "plot/colour.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace stray::plot {
namespace {

// 256 colours of an OpenCV colour map (BGR), from applyColorMap on a ramp.
cv::Mat colormap_lut(int colormap) {
  cv::Mat ramp(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i) ramp.at<uchar>(0, i) = static_cast<uchar>(i);
  cv::Mat lut;
  cv::applyColorMap(ramp, lut, colormap);
  return lut;
}

cv::Vec3b lut_colour(const cv::Mat& lut, double fraction) {
  const int i = std::clamp(static_cast<int>(std::floor(fraction * 256.0)), 0, 255);
  return lut.at<cv::Vec3b>(0, i);
}

}  // namespace

cv::Scalar palette_colour(int i) {
  // Tableau-10 in BGR: blue, orange, green, red, purple, brown, pink, grey, olive, cyan.
  static const std::array<cv::Scalar, 10> kPalette{
      cv::Scalar(180, 119, 31), cv::Scalar(14, 127, 255), cv::Scalar(44, 160, 44), cv::Scalar(40, 39, 214),
      cv::Scalar(189, 103, 148), cv::Scalar(75, 86, 140), cv::Scalar(194, 119, 227), cv::Scalar(127, 127, 127),
      cv::Scalar(34, 189, 188), cv::Scalar(207, 190, 23)};
  return kPalette[static_cast<std::size_t>(((i % 10) + 10) % 10)];
}

double ColorScale::fraction(double value) const {
  if (!std::isfinite(value)) return std::numeric_limits<double>::quiet_NaN();
  if (log) {
    if (value <= 0) return std::numeric_limits<double>::quiet_NaN();
    if (max <= min) return 1.0;
    return std::clamp((std::log10(value) - std::log10(min)) / (std::log10(max) - std::log10(min)), 0.0, 1.0);
  }
  if (max <= min) return 1.0;
  return std::clamp((value - min) / (max - min), 0.0, 1.0);
}

cv::Vec3b ColorScale::colour(double value) const {
  const double f = fraction(value);
  if (empty || std::isnan(f))
    return cv::Vec3b(static_cast<uchar>(floor_colour[0]), static_cast<uchar>(floor_colour[1]),
                     static_cast<uchar>(floor_colour[2]));
  return lut_colour(colormap_lut(colormap), f);
}

ColorScale data_colour_scale(const cv::Mat1f& values, bool log, std::optional<std::pair<double, double>> range,
                             int colormap) {
  ColorScale s;
  s.log = log;
  s.colormap = colormap;
  if (range) {
    if (!(range->second > range->first) || (log && range->first <= 0))
      throw_input_error("colour scale: range [{}, {}] must be increasing{}", range->first, range->second,
                        log ? " and positive on a log scale" : "");
    s.min = range->first;
    s.max = range->second;
    return s;
  }
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int r = 0; r < values.rows; ++r)
    for (int c = 0; c < values.cols; ++c) {
      const double v = values(r, c);
      if (!std::isfinite(v) || (log && v <= 0)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (!(hi >= lo)) {
    s.empty = true;
    s.min = 1;
    s.max = 10;
    return s;
  }
  if (hi == lo) {
    // One value only (a spot inside a single pixel, a uniform map): a colour bar needs a span, so
    // the data value becomes the top of one decade (log) or the middle of a ±10 % span (linear).
    if (log) {
      lo = hi / 10;
    } else {
      const double half = hi == 0 ? 1.0 : 0.1 * std::abs(hi);
      lo -= half;
      hi += half;
    }
  }
  s.min = lo;
  s.max = hi;
  return s;
}

cv::Mat colourize(const cv::Mat1f& values, const ColorScale& scale) {
  const cv::Mat lut = colormap_lut(scale.colormap);
  const cv::Vec3b floor(static_cast<uchar>(scale.floor_colour[0]), static_cast<uchar>(scale.floor_colour[1]),
                        static_cast<uchar>(scale.floor_colour[2]));
  cv::Mat out(values.size(), CV_8UC3);
  for (int r = 0; r < values.rows; ++r)
    for (int c = 0; c < values.cols; ++c) {
      const double f = scale.fraction(values(r, c));
      out.at<cv::Vec3b>(r, c) = (scale.empty || std::isnan(f)) ? floor : lut_colour(lut, f);
    }
  return out;
}

}  // namespace stray::plot
