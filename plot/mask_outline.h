#pragma once
// The outline of a focal-plane mask as closed polygons in metres (focal-plane coordinates of
// geometry/focal_mask.h), for overlaying on focal-plane maps: the N-slit gives three pieces (the
// two straight slits and the diagonal strip between them), a rectangle one, a disk a 180-gon.
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/focal_mask.h"

namespace stray::plot {

std::vector<std::vector<cv::Point2d>> mask_outline_m(const geometry::FocalMask& mask);

}  // namespace stray::plot
