#pragma once
// Image-quality figures of a prescription from the reference real-ray trace (real_ray.h): the
// on-axis spot at its best focus, the chief-ray field mapping (distortion) and vignetting.
//   Best focus: a ray arriving at (x, y) on the paraxial image plane with direction (a, b) per unit z
//   lands at (x + s a, y + s b) on the plane shifted by s, so the weighted spot variance about its
//   centroid is a quadratic in s, V(s) = V0 + 2 s C + s² D; its minimum, at s* = −C / D, is the
//   best-focus plane (an exact 1-D minimisation over the image-plane position for a fixed bundle).
//   Third-order spherical aberration puts s* two thirds of the way from the paraxial to the
//   marginal focus.
//   Distortion: (h_chief − EFL tan θ) / (EFL tan θ), h_chief the height of the real chief ray (aimed
//   at the centre of the paraxial entrance pupil) on the paraxial image plane.
#include <vector>

#include "optics/prescription.h"

namespace stray::optics {

struct BestFocus {
  double paraxial_rms_radius_m = 0.0;  // at the paraxial image plane
  double rms_radius_m = 0.0;           // at the best-focus plane
  double shift_m = 0.0;                // best-focus plane − paraxial image plane, along z
  double paraxial_image_z_m = 0.0;
};

// Collimated rays at field angle θ filling the entrance pupil (`rings` equal-area rings, as
// real_ray_spot_rms). InputError when the pupil cannot be found; zeros when no ray arrives.
BestFocus best_focus(const Prescription& lens, double wavelength_m, double field_angle_rad = 0.0, int rings = 32);

struct FieldPoint {
  double angle_rad = 0.0;
  double chief_ray_height_m = 0.0;   // NaN when the chief ray does not reach the image plane
  double paraxial_height_m = 0.0;    // EFL · tan θ
  double distortion = 0.0;           // (h_chief − EFL tan θ) / (EFL tan θ); 0 on the axis
};

// The real chief ray at field angle θ: through the centre of the paraxial entrance pupil, traced to
// the paraxial image plane.
FieldPoint field_point(const Prescription& lens, double wavelength_m, double field_angle_rad);

// Fraction of the entrance-pupil area whose rays do not reach the image plane at field angle θ
// (clipped by a semi-diameter, totally reflected, or missing a surface).
double vignetted_fraction(const Prescription& lens, double wavelength_m, double field_angle_rad, int rings = 32);

}  // namespace stray::optics
