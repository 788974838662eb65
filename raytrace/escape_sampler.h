#pragma once
// Next-event estimation towards the sky through the baffle's entrance opening (issue 16,
// docs/model.md §1.11). From a vertex x of an adjoint path, directions s towards a source are
// sampled from the one-sample mixture
//     p(s) = (1 − ε)·p_cap(s) + ε·p_hem(s),
//  - p_cap: a uniform point q on the entrance cap (a disk of radius R_c in the plane z = z_c just
//    above the mesh, centred on the boresight), s = (q − x)/|q − x|:
//    p_cap(s) = |q − x|²/(πR_c²·s_z) for directions whose ray crosses the cap, 0 for the others;
//  - p_hem: cosine-weighted about the vertex normal n, p_hem(s) = max(0, s·n)/π;
// so every direction of the vertex's hemisphere has a non-zero density (light that leaves through
// a side opening, or a vertex above the cap, is still sampled) while almost all samples go where
// light can come from. find_entrance_cap() places the cap over the opening: the mesh's top plane,
// radius the outer end of the first run of radii (from the axis out, 400 steps, 16 azimuths) at
// which a ray going down from the top meets no surface within the top 1 % of the mesh height (the
// opening of the front lip), plus one step. Any cap gives an unbiased estimate; the opening makes
// it an efficient one.
#include <Eigen/Core>

#include "core/random.h"
#include "raytrace/scene.h"

namespace stray::raytrace {

struct EntranceCap {
  double z_m = 0.0;
  double radius_m = 0.0;
  // Whether the ray from x along the unit direction s crosses the cap (x below it, going up).
  bool crossed_by(const Eigen::Vector3d& x_m, const Eigen::Vector3d& s) const {
    const double dz = z_m - x_m.z();
    if (!(dz > 0) || !(s.z() > 0)) return false;
    const double t = dz / s.z(), qx = x_m.x() + t * s.x(), qy = x_m.y() + t * s.y();
    return qx * qx + qy * qy <= radius_m * radius_m;
  }
};

EntranceCap find_entrance_cap(const Scene& scene);

class EscapeSampler {
 public:
  explicit EscapeSampler(const EntranceCap& cap, double hemisphere_chance = 0.05);

  struct Sample {
    Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // unit, towards the source
    double pdf_sr = 0.0;                                    // the mixture density of that direction
    bool valid = false;
  };
  // A direction from vertex x with unit normal n (pointing to the side light comes from).
  Sample sample(const Eigen::Vector3d& x_m, const Eigen::Vector3d& n, Rng& rng) const;
  // The mixture density of direction s (unit) at x with normal n, per steradian.
  double pdf(const Eigen::Vector3d& x_m, const Eigen::Vector3d& n, const Eigen::Vector3d& s) const;

  const EntranceCap& cap() const { return cap_; }

 private:
  double cap_pdf(const Eigen::Vector3d& x_m, const Eigen::Vector3d& s) const;
  EntranceCap cap_;
  double hemisphere_chance_;
};

}  // namespace stray::raytrace
