#include "plot/mask_outline.h"

#include <cmath>

#include "core/units.h"

namespace stray::plot {

std::vector<std::vector<cv::Point2d>> mask_outline_m(const geometry::FocalMask& mask) {
  using Kind = geometry::FocalMask::Kind;
  const auto b = mask.bounds_m();
  switch (mask.kind()) {
    case Kind::rectangle: return {{{b[0], b[1]}, {b[2], b[1]}, {b[2], b[3]}, {b[0], b[3]}}};
    case Kind::disk: {
      std::vector<cv::Point2d> ring;
      const double r = b[2];
      for (int i = 0; i < 180; ++i) {
        const double phi = 2 * kPi * i / 180;
        ring.emplace_back(r * std::cos(phi), r * std::sin(phi));
      }
      return {ring};
    }
    case Kind::nslit: {
      const double hl = mask.slit_half_length_m(), off = mask.slit_offset_m(), hw = mask.slit_width_m() / 2;
      auto straight = [&](double xc) {
        return std::vector<cv::Point2d>{{xc - hw, -hl}, {xc + hw, -hl}, {xc + hw, hl}, {xc - hw, hl}};
      };
      // Diagonal: centre line y = x·hl/off, vertical half-width w/(2 sin ξ), clipped to |x| ≤ off - hw
      // (the same strip FocalMask::transmits accepts).
      const double k = hl / off, vh = mask.slit_width_m() / std::sin(mask.diagonal_angle_rad()) / 2;
      const double xe = off - hw;
      const std::vector<cv::Point2d> diagonal{{-xe, -xe * k - vh}, {xe, xe * k - vh}, {xe, xe * k + vh},
                                              {-xe, -xe * k + vh}};
      return {straight(-off), straight(off), diagonal};
    }
  }
  return {};
}

}  // namespace stray::plot
