#pragma once
// A traced optical surface in the sensor frame (docs/model.md §5 "A lens prescription"): a conic or
// even asphere of a lens prescription (optics/prescription.h), or the detector plane, placed on the
// z axis. The sensor frame's z runs against the light (the light travels towards −z, the baffle is
// above z = 0 and the lens below), so a surface of sag u(r) (positive along the light) is the set
//     z = vertex_z − u(r),   r = √(x² + y²) ≤ radius_m.
// Intersections are exact and in double precision: a conic by the quadric
//     c r² + c (1 + k) u² − 2u = 0  on the branch through the vertex, (1 + k) c u ≤ 1,
// with both roots tested (a ray can cross a cap twice); an even asphere by Newton's method on
// u(s) − sag(r(s)) from the conic's roots. The surface's media: index_above on its +z side (the
// object side), index_below on its −z side; the normal_up() points to the +z side.
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "optics/prescription.h"

namespace stray::raytrace {

struct SurfaceScatter;  // raytrace/surface_scatter.h

struct OpticalSurface {
  enum class Kind {
    interface,  // a refracting surface between two media: Fresnel (or a coating) and Snell's law
    detector,   // the detector plane: absorbs (and scores) or reflects specularly with `reflectance`
  };
  Kind kind = Kind::interface;
  std::string name;
  optics::Surface shape;     // curvature, conic, aspheric terms (its thickness/material are not used)
  double vertex_z_m = 0.0;   // sensor-frame z of the vertex
  double radius_m = 0.0;     // traced aperture: r ≤ radius_m
  double index_above = 1.0;  // medium on the +z (object) side
  double index_below = 1.0;  // medium on the −z side
  // interface: an AR coating's reflectance (none: uncoated Fresnel); detector: its reflectance.
  std::optional<double> reflectance;
  // interface: its scatter (roughness, particles, ABg, a table) on both sides; null: none.
  std::shared_ptr<const SurfaceScatter> scatter;
  // interface: the paraxial transfer from just below the surface to the detector plane, for light
  // travelling down in the medium below: x_det = field_a·y + field_b_m·u (y the height on the
  // surface, u the ray's slope); used to aim scattered light at the mask (surface_scatter.h).
  double field_a = 0.0, field_b_m = 0.0;

  double z_at(double r_m) const { return vertex_z_m - shape.sag_m(r_m); }
  // Unit normal at a point of the surface, towards +z (the object side).
  Eigen::Vector3d normal_up(const Eigen::Vector3d& p_m) const;
  // The z range the surface spans within its aperture (for bounding boxes).
  void z_range(double& z_min_m, double& z_max_m) const;
};

// Smallest distance s in (tnear_m, tfar_m) at which origin + s·direction (unit) meets the surface
// within its aperture; none when it does not.
std::optional<double> intersect_optical(const OpticalSurface& surface, const Eigen::Vector3d& origin_m,
                                        const Eigen::Vector3d& direction, double tnear_m, double tfar_m);

// Rays leaving an optical surface start on it (exact double point) with this tnear instead of the
// mesh offset: the surface's own root near s = 0 is ~1e-16 m, and no lateral offset biases the spot.
inline constexpr double kOpticalTnearM = 1e-9;

}  // namespace stray::raytrace
