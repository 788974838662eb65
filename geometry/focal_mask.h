#pragma once
// Focal-plane mask shapes: the region of the focal plane z = -f whose light reaches the detector.
// Coordinates (x, y) in metres on the focal plane, origin on the boresight image point; the
// ideal lens maps a ray of direction d to x = f·d_x/(-d_z), y = f·d_y/(-d_z) (docs/model.md §1).
//
// The N-slit (docs/model.md §4): two straight slits of angular length η parallel to the spin axis
// (the y axis here), a apart in the scan direction (x), joined by a diagonal from the bottom of
// the first (x < 0) to the top of the second, at angle ξ to them with tan ξ = a/η. Each slit has
// angular width w measured across it. Straight slits are the rectangles |x ∓ f·tan(a/2)| ≤ f·w/2,
// |y| ≤ f·tan(η/2); the diagonal is the strip of perpendicular width f·w about the line joining
// the two slits' centre-line ends, clipped to the gap between the straight slits, so the three
// pieces never overlap and the transmitting area is exact:
//     area = 2·(f w)·L + (s − f w)·(f w)/sin ξ,   L = 2 f tan(η/2), s = 2 f tan(a/2)
// which equals docs/model.md's B·f² = f² w (2η + √(η²+a²)) to first order in w and the angles.
#include <array>
#include <string>

#include <Eigen/Core>

namespace stray::geometry {

struct NSlitShape {
  double length_rad = 0.0;   // η, slit angular length
  double spacing_rad = 0.0;  // a, distance between the straight slits
  double width_rad = 0.0;    // w, slit angular width
};

// Slit width w from the sky solid angle B of the transmitting area: w = B / (2η + √(η² + a²)).
double nslit_width_from_solid_angle(double solid_angle_sr, double length_rad, double spacing_rad);

class FocalMask {
 public:
  enum class Kind { rectangle, disk, nslit };

  // The whole field rectangle |x| ≤ half_x_m, |y| ≤ half_y_m (`--mask none`).
  static FocalMask rectangle(double half_x_m, double half_y_m);
  static FocalMask disk(double radius_m);
  static FocalMask nslit(const NSlitShape& shape, double focal_length_m);

  Kind kind() const { return kind_; }
  std::string describe() const;
  bool transmits(double x_m, double y_m) const;
  double area_m2() const;
  // Axis-aligned bounds [xmin, ymin, xmax, ymax] in metres.
  std::array<double, 4> bounds_m() const;
  // A point uniformly distributed over the transmitting area from two uniforms in [0, 1).
  Eigen::Vector2d sample_uniform(double u1, double u2) const;

  // N-slit details (kind() == nslit): the focal-plane geometry in metres.
  double slit_half_length_m() const { return half_length_m_; }
  double slit_offset_m() const { return offset_m_; }   // straight slits at x = ±offset
  double slit_width_m() const { return width_m_; }
  double diagonal_angle_rad() const;                    // ξ, from the y axis

 private:
  Kind kind_ = Kind::rectangle;
  double half_x_m_ = 0.0, half_y_m_ = 0.0, radius_m_ = 0.0;
  double half_length_m_ = 0.0, offset_m_ = 0.0, width_m_ = 0.0;
  double straight_area_m2() const;  // one straight slit
  double diagonal_area_m2() const;
  double diagonal_vertical_width_m() const;  // vertical extent of the diagonal strip, w/sin ξ
};

}  // namespace stray::geometry
