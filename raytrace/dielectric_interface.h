#pragma once
// The dielectric interface of docs/model.md §5: Fresnel reflectance (unpolarised), Snell's law in
// vector form, total internal reflection, an AR coating as a given reflectance.
//
// An event at a surface picks reflection with probability R and transmission with 1 − R (roulette
// on the Fresnel weights): the path's weight is unchanged, so power is conserved exactly and every
// ghost (any sequence of reflections) is sampled with its true probability. The choice is
// reciprocal (R is the same for both directions of travel), so the adjoint uses it unchanged.
// Radiance: a chain of refractions that starts and ends in air needs no n² factor (basic radiance
// L/n² is what refraction conserves, and the detector and the source are in air).
#include <Eigen/Core>

#include "core/random.h"

namespace stray::raytrace {

// Unpolarised Fresnel reflectance R = (r_s² + r_p²)/2 for light in medium n1 meeting medium n2 at
// cos θ_i (0 < cos θ_i ≤ 1); 1 beyond the critical angle.
double fresnel_reflectance(double cos_i, double n1, double n2);

// Snell's law: the refracted unit direction for incident unit direction d at a surface of unit
// normal n facing the incident side (d·n < 0), eta = n1/n2; false under total internal reflection.
bool refract(const Eigen::Vector3d& d, const Eigen::Vector3d& n, double eta, Eigen::Vector3d& out);

// Mirror reflection of d about the unit normal n.
inline Eigen::Vector3d reflect(const Eigen::Vector3d& d, const Eigen::Vector3d& n) { return d - 2.0 * d.dot(n) * n; }

// Both outcomes of an event at an interface (no draw), for sample_interface and for splitting:
// normal_up the surface's unit normal towards its +z side, index_above / index_below the media
// there; coating_reflectance < 0 means uncoated (Fresnel).
struct InterfaceFork {
  Eigen::Vector3d reflected, transmitted;  // transmitted: unset under total internal reflection
  double reflectance = 0.0;                // 1 under total internal reflection
  bool total_internal = false;
};
InterfaceFork fork_interface(const Eigen::Vector3d& d, const Eigen::Vector3d& normal_up, double index_above,
                             double index_below, double coating_reflectance);

struct InterfaceEvent {
  Eigen::Vector3d direction;  // unit, the new direction of travel
  bool reflected = false;     // Fresnel/coating reflection or total internal reflection
  bool total_internal = false;
  double reflectance = 0.0;   // R at this incidence (1 for TIR)
};

// One event at an interface (the arguments of fork_interface): reflection with probability R.
// One uniform draw.
InterfaceEvent sample_interface(const Eigen::Vector3d& d, const Eigen::Vector3d& normal_up, double index_above,
                                double index_below, double coating_reflectance, Rng& rng);

}  // namespace stray::raytrace
