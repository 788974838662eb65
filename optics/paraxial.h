#pragma once
// Paraxial (y–nu) analysis of a prescription, object at infinity (docs/model.md §5):
//   n'u' = n u − y c (n' − n),   y_next = y + t u'.
// Reflection is refraction into n' = −n (indices are signed: negative while the light runs
// towards −z, and thicknesses are negative there too, so z always grows with t).
// With a collimated input ray of height y_1: EFL = −y_1 / u'_last, BFL = −y_last / u'_last.
#include <cstddef>
#include <vector>

#include "optics/prescription.h"

namespace stray::optics {

// A paraxial ray between surfaces: height at the last surface met, reduced angle n·u after it, the
// signed index it travels in, and the z of that surface's vertex.
struct ParaxialRay {
  double y_m = 0.0;
  double nu = 0.0;
  double n = 1.0;
  double z_m = 0.0;

  double u() const { return nu / n; }
  // Move to the plane z (y += (z − z_now) u).
  void transfer_to(double z_m_next);
  // Refract (or, with n_after = −n, reflect) at a surface of paraxial curvature c.
  void refract(double curvature_per_m, double n_after_signed);
};

// The ray just after each surface of the prescription, starting in object space (air) with height
// y1 at the first vertex and angle u0.
std::vector<ParaxialRay> trace_paraxial(const Prescription& lens, double wavelength_m, double y1_m, double u0);

// The signed index after surface i: index_after(i) · direction_after(i).
double signed_index_after(const Prescription& lens, std::size_t i, double wavelength_m);

struct ParaxialResult {
  double wavelength_m = 0.0;
  double efl_m = 0.0;                 // −y_1/u'_last (±inf: afocal)
  double bfl_m = 0.0;                 // from the last vertex to the paraxial focus, along z
  double front_focal_z_m = 0.0;       // z of the front focal point from the first vertex (< 0: in front)
  double entrance_pupil_z_m = 0.0;    // z of the entrance pupil from the first vertex
  double entrance_pupil_diameter_m = 0.0;  // the file's ENPD, else EFL / F#, else the stop's image
  double stop_limited_epd_m = 0.0;    // the stop's semi-diameter imaged into object space (0: unknown)
  double f_number = 0.0;              // |EFL| / EPD
  double total_track_m = 0.0;         // first vertex to the image plane (sum of the thicknesses)
  double paraxial_image_z_m = 0.0;    // z of the paraxial focus from the first vertex
  double image_plane_defocus_m = 0.0; // image plane z − paraxial image z
  // Marginal ray (collimated, at the entrance-pupil edge) and chief ray (through the centre of the
  // stop, per radian of field angle) heights at each surface.
  std::vector<double> marginal_heights_m;
  std::vector<double> chief_heights_m_per_rad;
};

// InputError when the entrance pupil cannot be found (no ENPD/FNUM in the file and no stop
// semi-diameter, or a stop where the axial beam has zero height).
ParaxialResult analyse_paraxial(const Prescription& lens, double wavelength_m);

}  // namespace stray::optics
