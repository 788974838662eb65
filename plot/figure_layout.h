#pragma once
// The layout of a Figure's panels (plot/figure.h), shared by the files that draw one: text sizes
// for an image size, the cells of the panel grid, and for each Axes its data ranges, ticks, plot
// rectangle, data↔pixel maps and colour-bar rectangle. Internal to plot/figure*.cpp.
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "plot/axis.h"
#include "plot/figure.h"
#include "plot/text.h"

namespace stray::plot::figure_detail {

inline const cv::Scalar kInk(30, 30, 30);

struct Fonts {
  double f = 1;  // size factor, 1 at 1000×650
  TextStyle tick, label, title, panel_title, legend;
  double pad() const { return 10 * f; }
};

// Text styles for an image of `size`, or at a fixed `scale`.
Fonts fonts_for(cv::Size size, std::optional<double> scale);

struct Layout {
  cv::Rect plot;
  AxisMap xmap, ymap;
  TickSet xticks, yticks, cticks;
  std::string xlabel, ylabel;
  cv::Rect colour_bar;  // empty without one
  cv::Point2d title_at;
};

Layout layout_axes(const Axes& ax, const cv::Rect& cell, const Fonts& F);

// The panel cells of a rows × cols grid below a figure title of height `top`.
std::vector<cv::Rect> cells(cv::Size size, int rows, int cols, double top);
double figure_title_height(const std::string& title, const Fonts& F);

// "max 4.4x10^{-4}" / "min ..." (">= " / "<= " when data are clipped) at the colour bar's ends.
std::string colour_bar_end_label(const ColourBar& cb, bool top);

inline cv::Point2d to_px(const Layout& L, cv::Point2d p) { return {L.xmap.to_pixel(p.x), L.ymap.to_pixel(p.y)}; }

inline cv::Rect2d clip_of(const cv::Rect& r) { return cv::Rect2d(r.x - 0.5, r.y - 0.5, r.width + 1.0, r.height + 1.0); }

inline bool inside(const cv::Rect& r, cv::Point2d p) {
  return p.x >= r.x - 0.5 && p.x <= r.x + r.width + 0.5 && p.y >= r.y - 0.5 && p.y <= r.y + r.height + 0.5;
}

}  // namespace stray::plot::figure_detail
