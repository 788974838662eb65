#pragma once
// A Figure panel's bars: the colour bar beside the plot (ramp, ticks, the data range at its ends,
// an optional zero swatch and its label) and the scale bar at the lower left. Internal to
// plot/figure*.cpp.
#include <opencv2/core.hpp>

#include "plot/figure.h"
#include "plot/figure_layout.h"

namespace stray::plot::figure_detail {

void draw_colour_bar(cv::Mat& img, const ColourBar& cb, const Layout& L, const Fonts& F);
void draw_scale_bar(cv::Mat& img, const ScaleBar& sb, const Layout& L, const Fonts& F);

}  // namespace stray::plot::figure_detail
