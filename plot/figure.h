#pragma once
// A small plotting library on OpenCV: a Figure holds one or more Axes (a grid of panels), each
// with line/marker series (optional symmetric or asymmetric error bars), vertical/horizontal
// marker lines with labels, overlay polylines and points in data coordinates, an optional image
// layer with a colour bar and a scale bar, axis labels with units, a title and a legend.
// Render gives a CV_8UC3 BGR image; write it with plot/image_io.h (plot/picture_files.h writes it atomically).
//
//   Figure fig("PST of the vaned baffle");
//   Axes& ax = fig.axes();
//   ax.x = {"off-axis angle θ [°]"};
//   ax.y = {"PST", AxisScale::log10};
//   Series& s = ax.add_series("total", theta_deg, pst);
//   s.err_low = pst_err;  s.marker = Marker::circle;
//   ax.add_vline(field_edge_deg, "field edge");
//   cv::Mat png = fig.render();       // 1000×650 by default
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "plot/axis.h"
#include "plot/colour.h"
#include "plot/draw.h"

namespace stray::plot {

inline const cv::Size kDefaultFigureSize{1000, 650};

struct Series {
  std::string label;                   // legend text; empty: not in the legend
  std::vector<double> x, y;            // same length; non-finite (or ≤ 0 on a log axis) breaks the line
  std::vector<double> err_low;         // empty: no error bars; else one ≥ 0 value per point
  std::vector<double> err_high;        // empty with err_low given: symmetric bars
  std::optional<cv::Scalar> colour;    // BGR; default: the palette colour of the series index
  LineStyle line = LineStyle::solid;
  Marker marker = Marker::none;
  double line_width_px = 2.0;
  double marker_size_px = 4.5;
};

// A full-height (vertical) or full-width (horizontal) reference line: a field edge, an exclusion
// angle, a requirement level, a threshold, a detected time.
struct MarkerLine {
  bool vertical = true;
  double value = 0;
  std::string label;
  cv::Scalar colour{70, 70, 70};
  LineStyle line = LineStyle::dashed;
  double line_width_px = 1.5;
};

// An overlay outline in data coordinates (mask outline, visible cap, terminator, star track).
struct Polyline {
  std::string label;                   // legend entry when not empty
  std::vector<cv::Point2d> points;
  cv::Scalar colour{255, 255, 255};
  bool closed = false;
  LineStyle line = LineStyle::solid;
  double line_width_px = 1.5;
  double break_jump_x = 0;             // > 0: lift the pen where |Δx| exceeds it (longitude wrap)
};

// A labelled point in data coordinates (sub-satellite point, a star position).
struct PointMark {
  std::string label;                   // written beside the point
  cv::Point2d at;
  cv::Scalar colour{0, 0, 255};
  Marker marker = Marker::cross;
  double size_px = 7;
};

struct AxisSpec {
  AxisSpec() = default;
  AxisSpec(std::string label_, AxisScale scale_ = AxisScale::linear) : label(std::move(label_)), scale(scale_) {}
  std::string label;                   // with units, e.g. "off-axis angle θ [°]"
  AxisScale scale = AxisScale::linear;
  std::optional<double> min, max;      // default: fitted to the data
  std::optional<double> major_step;    // linear only, e.g. 30 for longitudes
};

// A raster drawn into the data rectangle [x_min, x_max] × [y_min, y_max]; row 0 is the top (y_max).
struct ImageLayer {
  cv::Mat bgr;                         // CV_8UC3
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
};

struct ColourBar {
  ColorScale scale;
  std::string label;                   // quantity and unit, e.g. "irradiance [W/m²]"
  bool show_floor = false;             // add a swatch saying which colour marks zero pixels
  bool clipped_low = false;            // data below scale.min exist: label the end "<= min"
  bool clipped_high = false;           // data above scale.max exist: label the end ">= max"
};

// A bar of `length` x-axis units drawn at the lower left of the plot area, with a label.
struct ScaleBar {
  double length = 1;
  std::string label;
};

enum class LegendPlace { best, upper_right, upper_left, lower_left, lower_right, none };

struct Axes {
  std::string title;
  AxisSpec x, y;
  std::vector<Series> series;
  std::vector<MarkerLine> marker_lines;
  std::vector<Polyline> polylines;
  std::vector<PointMark> points;
  std::optional<ImageLayer> image;
  std::optional<ColourBar> colour_bar;
  std::optional<ScaleBar> scale_bar;
  bool equal_aspect = false;           // same pixels per unit on x and y (maps)
  bool grid = true;                    // light grid at the major ticks (not over an image)
  LegendPlace legend = LegendPlace::best;

  Series& add_series(std::string label, std::vector<double> x, std::vector<double> y);
  MarkerLine& add_vline(double x, std::string label);
  MarkerLine& add_hline(double y, std::string label);
};

// Where an Axes landed in the rendered image: its plot rectangle and data↔pixel maps.
struct AxesFrame {
  cv::Rect plot_px;
  AxisMap x, y;
};

class Figure {
 public:
  explicit Figure(std::string title = "", int rows = 1, int cols = 1);

  Axes& axes(int index = 0);
  const Axes& axes(int index = 0) const;
  int axes_count() const { return static_cast<int>(axes_.size()); }
  const std::string& title() const { return title_; }
  void set_title(std::string title) { title_ = std::move(title); }
  // Text and line sizes: by default scaled with the image (1 at 1000×650, within 0.45..3); a
  // narrow panel of a composite may fix them to match its neighbours.
  void set_font_scale(double scale) { font_scale_ = scale; }

  cv::Mat render(cv::Size size = kDefaultFigureSize) const;  // CV_8UC3, white background
  std::vector<AxesFrame> frames(cv::Size size = kDefaultFigureSize) const;

 private:
  std::string title_;
  std::optional<double> font_scale_;
  int rows_ = 1, cols_ = 1;
  std::vector<Axes> axes_;
};

}  // namespace stray::plot
