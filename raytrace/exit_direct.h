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
#include "raytrace/sky_predictor.h"
#include "raytrace/scene.h"

namespace stray::raytrace {

class ExitDirect {
 public:
  // sky: the cap (whose projection makes the lens) and the shadow-ray predictor.
  ExitDirect(const Scene& scene, double exit_radius_m, const SkyPredictor& sky, double whole_disk_chance = 0.05);

  // What does not depend on the sample, for one direction s: the lens and its bounding box.
  struct Direction {
    Eigen::Vector3d s = Eigen::Vector3d::UnitZ();  // unit, towards the source
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // of the cap's projection along s
    Eigen::Vector2d u = Eigen::Vector2d::UnitX(), v = Eigen::Vector2d::UnitY();  // box axes
    double u0 = 0, u1 = 0, half = 0;  // box: [u0, u1] along u, [−half, half] along v
    double lens_area_m2 = 0, lens_chance = 0;
  };
  Direction prepare(const Eigen::Vector3d& towards_source) const;
  // One sample of cos θ·V(y, s)/(πR_e²·p(y)); miss_weight: the weight of a ray predicted blocked,
  // from the sample's one roulette draw (raytrace/sky_predictor.h: 1/chance or 0).
  double sample(const Direction& d, double miss_weight, Rng& rng) const;

 private:
  const Scene& scene_;
  double exit_radius_m_;
  const SkyPredictor& sky_;
  double whole_disk_chance_;
};

// Area of the intersection of two disks of radii r1, r2 whose centres are d apart.
double disk_overlap_area_m2(double r1, double r2, double d);

}  // namespace stray::raytrace
