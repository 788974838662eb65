#include "sensor/starmapper.h"

#include <cmath>

#include "core/error.h"
#include "core/units.h"

namespace stray::sensor {

double band_solid_angle_sr(double band_width_rad, double axis_angle_rad) {
  return 4 * kPi * std::sin(axis_angle_rad) * std::sin(band_width_rad / 2);
}

double expected_stars_per_revolution(double stars_on_sky, double band_width_rad, double axis_angle_rad) {
  return stars_on_sky * band_solid_angle_sr(band_width_rad, axis_angle_rad) / (4 * kPi);
}

double NSlitDesign::xi_rad() const { return std::atan2(spacing_rad, length_rad); }

NSlitDesign design_nslit(double focal_length_m) {
  NSlitDesign d;
  d.length_rad = deg_to_rad(6.0);
  d.spacing_rad = deg_to_rad(3.0);
  const double b_sr = 0.54 * kDegToRad * kDegToRad;
  d.width_rad = geometry::nslit_width_from_solid_angle(b_sr, d.length_rad, d.spacing_rad);
  d.focal_length_m = focal_length_m;
  return d;
}

CrossingAzimuths crossing_azimuths(const NSlitDesign& design, double latitude_rad) {
  // Straight slits at X = ∓f tan(a/2) ⇔ ψ = ∓a/2 for every latitude. Diagonal: Y = k X with
  // k = tan(η/2)/tan(a/2) ⇔ tan R / cos ψ = k tan ψ ⇔ sin ψ = tan R / k.
  const double k = std::tan(design.length_rad / 2) / std::tan(design.spacing_rad / 2);
  const double s = std::tan(latitude_rad) / k;
  if (!(std::abs(s) < 1))
    throw_input_error("N-slit: latitude {}° does not cross the diagonal", rad_to_deg(latitude_rad));
  return {-design.spacing_rad / 2, std::asin(s), design.spacing_rad / 2};
}

PulseTimes crossing_times(const NSlitDesign& design, double latitude_rad, double spin_rate_rad_s) {
  const CrossingAzimuths az = crossing_azimuths(design, latitude_rad);
  return {(az.diagonal_rad - az.first_rad) / spin_rate_rad_s, (az.second_rad - az.first_rad) / spin_rate_rad_s};
}

double spin_rate_from_t2(const NSlitDesign& design, double t2_s) { return design.spacing_rad / t2_s; }

double latitude_first_order_rad(const NSlitDesign& design, double t1_s, double t2_s) {
  return design.length_rad * (t1_s / t2_s - 0.5);
}

double latitude_exact_rad(const NSlitDesign& design, double t1_s, double t2_s) {
  const double phi = spin_rate_from_t2(design, t2_s) * t1_s;
  const double h = design.length_rad / 2;
  const double cot_xi = design.length_rad / design.spacing_rad;
  return std::atan((-std::sin(h) * std::cos(phi) + std::sin(phi) * cot_xi) / std::cos(h));
}

double latitude_mask_inverse_rad(const NSlitDesign& design, double t1_s, double t2_s) {
  const double phi = spin_rate_from_t2(design, t2_s) * t1_s;
  const double k = std::tan(design.length_rad / 2) / std::tan(design.spacing_rad / 2);
  return std::atan(k * std::sin(phi - design.spacing_rad / 2));
}

double latitude_per_t1_rad(const NSlitDesign& design, double spin_rate_rad_s) {
  return design.length_rad / design.spacing_rad * spin_rate_rad_s;
}

}  // namespace stray::sensor
