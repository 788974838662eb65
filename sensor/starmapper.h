#pragma once
// The spinning-satellite starmapper (docs/model.md §4): scan-band geometry, N-slit crossing times of a
// star (forward model, exact spherical geometry) and the recovery of spin rate, longitude
// difference and band latitude from the three pulse times.
//
// Frame: spin axis = y; the boresight z is perpendicular to it (Φ = 90°); the scan moves the sky
// image in +x on the tangent plane. A star at band latitude R and azimuth ψ about the spin axis has
// direction (cos R sin ψ, sin R, cos R cos ψ); its gnomonic tangent-plane point (focal length f) is
//     X = f tan ψ,   Y = f tan R / cos ψ.
// The lens inverts the image (x, y) → (−x, −y); the N-slit is symmetric under that point inversion,
// so the mask is used directly in these sky-oriented coordinates.
#include "geometry/focal_mask.h"

namespace stray::sensor {

// Band solid angle A = 4π sinΦ sin(η/2) [sr] for optical axis at Φ to the spin axis, band width η.
double band_solid_angle_sr(double band_width_rad, double axis_angle_rad);
// Expected stars per revolution n = m·A/(4π) for m stars on the whole sky.
double expected_stars_per_revolution(double stars_on_sky, double band_width_rad, double axis_angle_rad);

// The N-slit of docs/model.md §4 in sky angles; the focal-plane mask is geometry::FocalMask::nslit.
struct NSlitDesign {
  double length_rad = 0.0;   // η
  double spacing_rad = 0.0;  // a
  double width_rad = 0.0;    // w
  double focal_length_m = 1.0;
  geometry::NSlitShape shape() const { return {length_rad, spacing_rad, width_rad}; }
  geometry::FocalMask mask() const { return geometry::FocalMask::nslit(shape(), focal_length_m); }
  double xi_rad() const;  // ξ with tan ξ = a/η (docs/model.md)
};

// Design N-slit: η = 6°, a = 3°, w from B = 0.54 deg², focal length as given.
NSlitDesign design_nslit(double focal_length_m);

// Azimuths ψ [rad] at which the centre of a star at latitude R crosses the centre lines of the
// three slits of the mask (first straight, diagonal, second straight) — exact for the planar mask
// (straight focal-plane lines are great circles on the sky).
struct CrossingAzimuths {
  double first_rad = 0.0, diagonal_rad = 0.0, second_rad = 0.0;
};
CrossingAzimuths crossing_azimuths(const NSlitDesign& design, double latitude_rad);

// Pulse times relative to the first straight slit at a steady spin rate ω [rad/s].
struct PulseTimes {
  double t1_s = 0.0;  // diagonal
  double t2_s = 0.0;  // second straight slit
};
PulseTimes crossing_times(const NSlitDesign& design, double latitude_rad, double spin_rate_rad_s);

// Recovery (docs/model.md §4).
double spin_rate_from_t2(const NSlitDesign& design, double t2_s);                  // ω = a / t2
inline double longitude_difference_rad(double spin_rate_rad_s, double t_s) { return spin_rate_rad_s * t_s; }
double latitude_first_order_rad(const NSlitDesign& design, double t1_s, double t2_s);  // η(t1/t2 − 1/2)
// tan R = (−sin(η/2) cos(ωt1) + sin(ωt1) cot ξ) / cos(η/2): the diagonal taken as the great
// circle through the bottom of the first slit (latitude −η/2) at angle ξ to it (docs/model.md).
double latitude_exact_rad(const NSlitDesign& design, double t1_s, double t2_s);
// Exact inverse of the planar mask geometry: tan R = k sin(ω t1 − a'/2), k = tan(η/2)/tan(a/2).
double latitude_mask_inverse_rad(const NSlitDesign& design, double t1_s, double t2_s);
// dR/dt1 = (η/a)·ω = ω cot ξ (= 2ω for η = 2a).
double latitude_per_t1_rad(const NSlitDesign& design, double spin_rate_rad_s);

}  // namespace stray::sensor
