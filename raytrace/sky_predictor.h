#pragma once
// Which shadow rays can reach the sky: a predictor for the adjoint's shadow rays and the exit-side
// direct part (issue 16, docs/model.md §1.7). A ray from x along s (going up) is predicted to
// reach the sky when it crosses the entrance cap (raytrace/escape_sampler.h) and no opaque ring
// strictly above x. The rings are the baffle's flat annular faces (the vanes' and the lip's top
// and bottom faces, the tube's end), found by a scan of the mesh: vertical rays down from above
// it at 400 radii × 16 azimuths, each followed through every surface it meets (up to 64). A ring
// is a height z and a run of scanned radii [r0, r1] at which every azimuth's ray crosses a
// surface at z (within 1e-7 of the mesh height; a ray steps 1e-5 of the mesh height past each
// surface it meets); it is trusted half a radius step inside its run.
//
// Only a prediction: a ray predicted blocked is traced by a roulette (in the adjoint probability
// 1/64, weight 64; one draw per vertex for all of its such rays), so every estimate stays
// unbiased for any mesh. Where the prediction is right, as on every generated baffle (a vane is
// opaque from its aperture out to the tube), the numbers are those of tracing every ray, bit for
// bit, and the blocked rays are not traced.
#include <span>
#include <vector>

#include <Eigen/Core>

#include "core/random.h"
#include "raytrace/escape_sampler.h"
#include "raytrace/scene.h"

namespace stray::raytrace {

struct OpaqueRing {
  double z_m = 0.0;
  double r0_m = 0.0, r1_m = 0.0;  // trusted radii (half a scan step inside the scanned run)
};

class SkyPredictor {
 public:
  // The cap and the rings of `scene`.
  static SkyPredictor scan(const Scene& scene, const EntranceCap& cap);

  // Whether the ray from x along the unit s is predicted to reach the sky.
  bool predicts_sky(const Eigen::Vector3d& x_m, const Eigen::Vector3d& s) const {
    if (!cap_.crossed_by(x_m, s)) return false;
    for (const OpaqueRing& ring : rings_) {  // top first
      const double dz = ring.z_m - x_m.z();
      if (dz <= tolerance_m_) break;  // this ring and the rest are not above x
      const double t = dz / s.z(), qx = x_m.x() + t * s.x(), qy = x_m.y() + t * s.y();
      const double rho2 = qx * qx + qy * qy;
      if (rho2 >= ring.r0_m * ring.r0_m && rho2 <= ring.r1_m * ring.r1_m) return false;
    }
    return true;
  }
  // The weight of the shadow ray from x along s: 1 when predicted to reach the sky, else the
  // vertex's roulette weight (side_miss_weight(): 1/chance or 0, not traced).
  double shadow_weight(const Eigen::Vector3d& x_m, const Eigen::Vector3d& s, double miss_weight) const {
    return predicts_sky(x_m, s) ? 1.0 : miss_weight;
  }

  const EntranceCap& cap() const { return cap_; }
  std::span<const OpaqueRing> rings() const { return rings_; }

 private:
  EntranceCap cap_;
  std::vector<OpaqueRing> rings_;  // by height, top first
  double tolerance_m_ = 0.0;       // a ring must be this far above x to count
};

// One roulette draw for a vertex's (or a direct sample's) rays predicted blocked: weight 1/chance
// with probability `chance`, else 0 (none of them traced). Unbiased direction by direction.
inline double side_miss_weight(double chance, Rng& rng) { return rng.uniform() < chance ? 1.0 / chance : 0.0; }

}  // namespace stray::raytrace
