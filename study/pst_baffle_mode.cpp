// `stray pst --baffle` defaults and focal field (study/pst_baffle_mode.h).
#include "study/pst_baffle_mode.h"

#include <cmath>

#include "core/error.h"
#include "core/units.h"

namespace stray::study {

void check_pst_optics(double aperture_radius_mm, double focal_length_mm) {
  if (!(aperture_radius_mm > 0 && std::isfinite(aperture_radius_mm)))
    throw_input_error("--aperture-radius-mm: must be positive and finite (got {})", aperture_radius_mm);
  if (!(focal_length_mm > 0 && std::isfinite(focal_length_mm)))
    throw_input_error("--focal-length-mm: must be positive and finite (got {})", focal_length_mm);
}

geometry::FocalMask pst_field_rectangle(double focal_length_m) {
  return geometry::FocalMask::rectangle(focal_length_m * std::tan(deg_to_rad(kPstFieldXDeg / 2)),
                                        focal_length_m * std::tan(deg_to_rad(kPstFieldYDeg / 2)));
}

geometry::FocalMask pst_focal_mask(const std::string& mask, double focal_length_m, double slit_width_deg) {
  if (mask == "none") return pst_field_rectangle(focal_length_m);
  if (mask != "nslit") throw_input_error("--mask {}: not one of none, nslit", mask);
  geometry::NSlitShape shape;
  shape.length_rad = deg_to_rad(kPstSlitLengthDeg);
  shape.spacing_rad = deg_to_rad(kPstSlitSpacingDeg);
  if (slit_width_deg != 0.0 && !(slit_width_deg > 0.0 && slit_width_deg < kPstSlitSpacingDeg))
    throw_input_error("--slit-width-deg {}: the N-slit width must be positive and below the slit spacing {} deg",
                      slit_width_deg, kPstSlitSpacingDeg);
  shape.width_rad = slit_width_deg > 0 ? deg_to_rad(slit_width_deg)
                                       : geometry::nslit_width_from_solid_angle(
                                             kPstSlitSolidAngleDeg2 * kDegToRad * kDegToRad, shape.length_rad,
                                             shape.spacing_rad);
  return geometry::FocalMask::nslit(shape, focal_length_m);
}

}  // namespace stray::study
