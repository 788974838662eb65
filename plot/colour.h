#pragma once
// Colours for plots: the series palette and false-colour scales for rasters (OpenCV colour maps).
// A ColorScale maps a value in [min, max] (linear or log10) to one of 256 colours of an OpenCV
// colour map; values outside are clamped to the end colours. On a log scale, zero and negative
// pixels cannot be placed: they get `floor_colour` (a grey unlike any colour of the map), which
// the colour bar states.
#include <optional>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace stray::plot {

// The i-th colour of a 10-colour qualitative palette (BGR), for series and overlays.
cv::Scalar palette_colour(int i);

struct ColorScale {
  double min = 0, max = 1;  // in the raster's unit
  bool log = true;
  int colormap = cv::COLORMAP_VIRIDIS;   // any cv::ColormapTypes
  cv::Scalar floor_colour{70, 70, 70};   // BGR, for non-positive pixels on a log scale
  bool empty = false;                    // no usable pixel: the whole map is floor colour

  // Position of a value along the scale in [0, 1] (clamped); NaN for non-positive on log.
  double fraction(double value) const;
  cv::Vec3b colour(double value) const;
};

// A scale spanning the data: [min, max] of the positive pixels (log) or of the finite pixels
// (linear), unless `range` is given. With no usable pixel the scale is `empty` (range [1, 10]);
// with a single value v it spans [v/10, v] (log) or v ± 10 % (linear).
ColorScale data_colour_scale(const cv::Mat1f& values, bool log, std::optional<std::pair<double, double>> range = {},
                             int colormap = cv::COLORMAP_VIRIDIS);

// False-colour image (CV_8UC3) of the raster; NaN pixels are drawn in floor colour too.
cv::Mat colourize(const cv::Mat1f& values, const ColorScale& scale);

}  // namespace stray::plot
