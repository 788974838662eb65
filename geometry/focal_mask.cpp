#include "geometry/focal_mask.h"

#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "core/units.h"

namespace stray::geometry {

double nslit_width_from_solid_angle(double solid_angle_sr, double length_rad, double spacing_rad) {
  return solid_angle_sr / (2.0 * length_rad + std::hypot(length_rad, spacing_rad));
}

FocalMask FocalMask::rectangle(double half_x_m, double half_y_m) {
  if (!(half_x_m > 0 && half_y_m > 0 && std::isfinite(half_x_m) && std::isfinite(half_y_m)))
    throw_input_error("focal mask: rectangle half-sizes must be positive and finite (got {} m, {} m)",
                      half_x_m, half_y_m);
  FocalMask m;
  m.kind_ = Kind::rectangle;
  m.half_x_m_ = half_x_m;
  m.half_y_m_ = half_y_m;
  return m;
}

FocalMask FocalMask::disk(double radius_m) {
  if (!(radius_m > 0 && std::isfinite(radius_m)))
    throw_input_error("focal mask: disk radius must be positive and finite (got {} m)", radius_m);
  FocalMask m;
  m.kind_ = Kind::disk;
  m.radius_m_ = radius_m;
  return m;
}

FocalMask FocalMask::nslit(const NSlitShape& s, double focal_length_m) {
  if (!(focal_length_m > 0 && std::isfinite(focal_length_m)))
    throw_input_error("focal mask: focal length must be positive (got {} m)", focal_length_m);
  if (!(s.length_rad > 0 && s.length_rad < kPi / 2))
    throw_input_error("focal mask: N-slit length must be in (0°, 90°) (got {}°)", rad_to_deg(s.length_rad));
  if (!(s.spacing_rad > 0 && s.spacing_rad < kPi / 2))
    throw_input_error("focal mask: N-slit spacing must be in (0°, 90°) (got {}°)", rad_to_deg(s.spacing_rad));
  if (!(s.width_rad > 0 && s.width_rad < s.spacing_rad))
    throw_input_error("focal mask: N-slit width must be positive and below the slit spacing "
                      "(got width {}°, spacing {}°)", rad_to_deg(s.width_rad), rad_to_deg(s.spacing_rad));
  FocalMask m;
  m.kind_ = Kind::nslit;
  m.half_length_m_ = focal_length_m * std::tan(s.length_rad / 2);
  m.offset_m_ = focal_length_m * std::tan(s.spacing_rad / 2);
  m.width_m_ = focal_length_m * s.width_rad;
  return m;
}

double FocalMask::diagonal_angle_rad() const { return std::atan2(2 * offset_m_, 2 * half_length_m_); }
double FocalMask::straight_area_m2() const { return width_m_ * 2 * half_length_m_; }
double FocalMask::diagonal_vertical_width_m() const { return width_m_ / std::sin(diagonal_angle_rad()); }
double FocalMask::diagonal_area_m2() const {
  return (2 * offset_m_ - width_m_) * diagonal_vertical_width_m();
}

double FocalMask::area_m2() const {
  switch (kind_) {
    case Kind::rectangle: return 4 * half_x_m_ * half_y_m_;
    case Kind::disk: return kPi * radius_m_ * radius_m_;
    case Kind::nslit: return 2 * straight_area_m2() + diagonal_area_m2();
  }
  return 0.0;
}

bool FocalMask::transmits(double x, double y) const {
  switch (kind_) {
    case Kind::rectangle: return std::abs(x) <= half_x_m_ && std::abs(y) <= half_y_m_;
    case Kind::disk: return x * x + y * y <= radius_m_ * radius_m_;
    case Kind::nslit: {
      const double hw = width_m_ / 2;
      if (std::abs(y) <= half_length_m_ && (std::abs(x - offset_m_) <= hw || std::abs(x + offset_m_) <= hw))
        return true;
      if (std::abs(x) >= offset_m_ - hw) return false;
      // Diagonal centre line from (-offset, -L/2) to (+offset, +L/2): y = x·(L/2)/offset.
      const double y_centre = x * half_length_m_ / offset_m_;
      return std::abs(y - y_centre) <= diagonal_vertical_width_m() / 2;
    }
  }
  return false;
}

std::array<double, 4> FocalMask::bounds_m() const {
  switch (kind_) {
    case Kind::rectangle: return {-half_x_m_, -half_y_m_, half_x_m_, half_y_m_};
    case Kind::disk: return {-radius_m_, -radius_m_, radius_m_, radius_m_};
    case Kind::nslit: {
      const double hx = offset_m_ + width_m_ / 2;
      const double hy = std::max(half_length_m_, (offset_m_ - width_m_ / 2) * half_length_m_ / offset_m_ +
                                                      diagonal_vertical_width_m() / 2);
      return {-hx, -hy, hx, hy};
    }
  }
  return {0, 0, 0, 0};
}

Eigen::Vector2d FocalMask::sample_uniform(double u1, double u2) const {
  switch (kind_) {
    case Kind::rectangle: return {(2 * u1 - 1) * half_x_m_, (2 * u2 - 1) * half_y_m_};
    case Kind::disk: {
      const double r = radius_m_ * std::sqrt(u1), phi = 2 * kPi * u2;
      return {r * std::cos(phi), r * std::sin(phi)};
    }
    case Kind::nslit: {
      // Pick a piece with probability ∝ its area, then reuse u1 within that piece.
      const double a_straight = straight_area_m2(), total = area_m2();
      double t = u1 * total;
      if (t < 2 * a_straight) {
        const double side = t < a_straight ? -1.0 : 1.0;
        const double f = (t < a_straight ? t : t - a_straight) / a_straight;  // [0,1)
        return {side * offset_m_ + (f - 0.5) * width_m_, (2 * u2 - 1) * half_length_m_};
      }
      const double f = (t - 2 * a_straight) / diagonal_area_m2();
      const double x = (2 * f - 1) * (offset_m_ - width_m_ / 2);
      return {x, x * half_length_m_ / offset_m_ + (u2 - 0.5) * diagonal_vertical_width_m()};
    }
  }
  return {0, 0};
}

std::string FocalMask::describe() const {
  switch (kind_) {
    case Kind::rectangle: return fmt::format("rectangle {:.3f} x {:.3f} mm", 2e3 * half_x_m_, 2e3 * half_y_m_);
    case Kind::disk: return fmt::format("disk of radius {:.3f} mm", 1e3 * radius_m_);
    case Kind::nslit:
      return fmt::format("N-slit: slits {:.3f} mm long, {:.3f} mm apart, {:.4f} mm wide, diagonal at {:.2f}°",
                         2e3 * half_length_m_, 2e3 * offset_m_, 1e3 * width_m_, rad_to_deg(diagonal_angle_rad()));
  }
  return {};
}

}  // namespace stray::geometry
