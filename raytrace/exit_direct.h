#pragma once
// The direct (unscattered) part of the exit-aperture PST, from the exit side (issue 16,
// docs/model.md §1.11): PST_d(s) = cos θ·P(V(y, s)), the fraction of the exit disk (radius R_e)
// from which a ray towards the source s leaves the scene unobstructed, times cos θ. Unobstructed
// rays cross the entrance cap (raytrace/escape_sampler.h) except through side openings, so y is
// drawn from the mixture
//     p(y) = (1 − ε)·[y ∈ L_s]/A_L + ε/(πR_e²),
// L_s the lens where the exit disk overlaps the cap projected along s onto z = 0 (a disk of the
// cap's radius centred at −z_c·(s_x, s_y)/s_z; A_L its closed-form area, y uniform in it by
// rejection from its bounding box), and scores cos θ·V(y, s)/(πR_e²·p(y)). Near the geometric
// cut-off this concentrates the samples on the sliver that still sees the sky.
#include <Eigen/Core>

#include "core/random.h"
#include "raytrace/escape_sampler.h"
#include "raytrace/scene.h"

namespace stray::raytrace {

class ExitDirect {
 public:
  // side_chance: the probability of tracing a ray that misses the cap (raytrace/adjoint_estimator.h).
  ExitDirect(const Scene& scene, double exit_radius_m, const EntranceCap& cap, double side_chance,
             double whole_disk_chance = 0.05);
  // One sample of cos θ·V(y, s)/(πR_e²·p(y)) for the unit direction s towards the source.
  double sample(const Eigen::Vector3d& towards_source, Rng& rng) const;

 private:
  const Scene& scene_;
  double exit_radius_m_;
  EntranceCap cap_;
  double side_chance_, whole_disk_chance_;
};

// Area of the intersection of two disks of radii r1, r2 whose centres are d apart.
double disk_overlap_area_m2(double r1, double r2, double d);

}  // namespace stray::raytrace
