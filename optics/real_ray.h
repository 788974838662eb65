#pragma once
// A reference real-ray trace through a prescription: exact intersections with conic surfaces (a
// quadratic on the branch through the vertex) and even aspheres (Newton from the conic hit), Snell's
// law in vector form (docs/model.md §5), mirror reflection, total internal reflection detected, rays
// beyond a surface's semi-diameter stopped. Object at infinity; rays aimed at the paraxial entrance
// pupil (no real-ray aiming). The ray tracer of the stray-light runs lives in raytrace/; this one
// gives the spot size the CLI reports (`spot_rms_um`) and a check of the paraxial results.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "optics/prescription.h"

namespace stray::optics {

enum class RayFate { arrived, missed, vignetted, total_internal_reflection };

struct RealRayResult {
  RayFate fate = RayFate::arrived;
  std::size_t surface = 0;      // where the ray stopped (fate != arrived)
  Eigen::Vector3d position_m;   // at the image plane (arrived) or the last point reached
  Eigen::Vector3d direction;    // unit
};

// Trace one ray (origin in object space, in front of the first surface) to the plane z = image_z_m.
// z is along the axis, the first vertex at z = 0. With `path`, the origin, every surface hit and
// (arrived) the image-plane point are appended to it.
RealRayResult trace_real_ray(const Prescription& lens, double wavelength_m, const Eigen::Vector3d& origin_m,
                             const Eigen::Vector3d& direction, double image_z_m,
                             std::vector<Eigen::Vector3d>* path = nullptr);

// The origin of a collimated ray at field angle θ (direction (0, sin θ, cos θ)) that crosses the
// entrance-pupil plane z_pupil_m at (x, y), placed in front of everything the first surface can reach.
Eigen::Vector3d collimated_ray_origin(const Prescription& lens, double field_angle_rad, double pupil_x_m,
                                      double pupil_y_m, double z_pupil_m);

// One ray of a pupil sampling: its weight (area share, the weights sum to 1) and what became of it.
struct PupilRay {
  double weight = 0.0;
  RealRayResult ray;
};

// Collimated rays at field angle θ (in the y–z plane) filling the paraxial entrance pupil on `rings`
// equal-area rings (ring k has 6k + 6 rays), traced to the paraxial image plane (`image_z_m`).
struct PupilRays {
  double image_z_m = 0.0;
  std::vector<PupilRay> rays;
};
PupilRays trace_pupil_rays(const Prescription& lens, double wavelength_m, double field_angle_rad, int rings);

struct SpotResult {
  double rms_radius_m = 0.0;  // about the centroid, over the rays that arrive
  double centroid_y_m = 0.0;  // the centroid's height (x is 0 by symmetry of the sampling)
  double image_z_m = 0.0;     // the paraxial image plane the spot is taken in
  double transmitted_fraction = 0.0;  // of the entrance-pupil area (vignetting, TIR)
  std::size_t rays = 0, arrived = 0, vignetted = 0, total_internal_reflection = 0, missed = 0;
};

// Collimated rays at field angle θ (in the y–z plane) filling the paraxial entrance pupil on `rings`
// equal-area rings (ring k has 6k + 6 rays, weighted by its area share), traced to the paraxial
// image plane at that wavelength. InputError when the entrance pupil cannot be found.
SpotResult real_ray_spot_rms(const Prescription& lens, double wavelength_m, double field_angle_rad = 0.0,
                             int rings = 32);

}  // namespace stray::optics
