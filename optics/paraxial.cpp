#include "optics/paraxial.h"

#include <cmath>
#include <limits>

#include "core/error.h"

namespace stray::optics {

void ParaxialRay::transfer_to(double z_m_next) {
  y_m += (z_m_next - z_m) * u();
  z_m = z_m_next;
}

void ParaxialRay::refract(double curvature_per_m, double n_after_signed) {
  nu -= y_m * curvature_per_m * (n_after_signed - n);
  n = n_after_signed;
}

double signed_index_after(const Prescription& lens, std::size_t i, double wavelength_m) {
  return lens.direction_after(i) * lens.index_after(i, wavelength_m);
}

std::vector<ParaxialRay> trace_paraxial(const Prescription& lens, double wavelength_m, double y1_m, double u0) {
  std::vector<ParaxialRay> after;
  after.reserve(lens.surfaces.size());
  ParaxialRay ray{y1_m, u0, 1.0, 0.0};
  for (std::size_t i = 0; i < lens.surfaces.size(); ++i) {
    ray.transfer_to(lens.vertex_z_m(i));
    ray.refract(lens.surfaces[i].paraxial_curvature_per_m(), signed_index_after(lens, i, wavelength_m));
    after.push_back(ray);
  }
  return after;
}

ParaxialResult analyse_paraxial(const Prescription& lens, double wavelength_m) {
  const std::string& at = lens.source.empty() ? lens.name : lens.source;
  STRAY_CHECK(!lens.surfaces.empty());
  ParaxialResult r;
  r.wavelength_m = wavelength_m;
  // Two rays span every paraxial ray: A collimated at unit height, B through the first vertex at unit angle.
  const auto a = trace_paraxial(lens, wavelength_m, 1.0, 0.0);
  const auto b = trace_paraxial(lens, wavelength_m, 0.0, 1.0);
  const double ua = a.back().u(), ub = b.back().u();
  const double z_last = lens.vertex_z_m(lens.surfaces.size() - 1);
  const double inf = std::numeric_limits<double>::infinity();
  r.efl_m = ua != 0.0 ? -1.0 / ua : inf;
  r.bfl_m = ua != 0.0 ? -a.back().y_m / ua : inf;
  // The ray αA + B leaving parallel (α = −u'_B/u'_A) crosses the axis in object space at z = −α.
  r.front_focal_z_m = ua != 0.0 ? ub / ua : -inf;
  r.total_track_m = lens.image_plane_z_m();
  r.paraxial_image_z_m = z_last + r.bfl_m;
  r.image_plane_defocus_m = r.total_track_m - r.paraxial_image_z_m;

  // Entrance pupil: the chief ray αA + B meets the stop's centre (α = −y_B,s/y_A,s) and crosses
  // the axis in object space at z = −α; the stop's edge images to a collimated height sd/|y_A,s|.
  const std::size_t s = lens.stop_index();
  const double yas = a[s].y_m, ybs = b[s].y_m;
  if (yas == 0.0) throw_input_error("{}: the stop (surface {}) sits at a paraxial focus: no entrance pupil", at, s + 1);
  r.entrance_pupil_z_m = ybs / yas;
  if (lens.surfaces[s].semi_diameter_m) r.stop_limited_epd_m = 2.0 * *lens.surfaces[s].semi_diameter_m / std::abs(yas);
  if (lens.entrance_pupil_diameter_m) {
    r.entrance_pupil_diameter_m = *lens.entrance_pupil_diameter_m;
  } else if (lens.image_f_number) {
    if (!std::isfinite(r.efl_m)) throw_input_error("{}: an F/# is given but the lens is afocal", at);
    r.entrance_pupil_diameter_m = std::abs(r.efl_m) / *lens.image_f_number;
  } else if (r.stop_limited_epd_m > 0.0) {
    r.entrance_pupil_diameter_m = r.stop_limited_epd_m;
  } else {
    throw_input_error("{}: no entrance pupil: the file states no pupil diameter or F/# and the stop "
                      "(surface {}) has no semi-diameter", at, s + 1);
  }
  r.f_number = std::abs(r.efl_m) / r.entrance_pupil_diameter_m;

  const double alpha = -ybs / yas;
  const double half_epd = 0.5 * r.entrance_pupil_diameter_m;
  for (std::size_t i = 0; i < a.size(); ++i) {
    r.marginal_heights_m.push_back(half_epd * a[i].y_m);
    r.chief_heights_m_per_rad.push_back(alpha * a[i].y_m + b[i].y_m);
  }
  return r;
}

}  // namespace stray::optics
