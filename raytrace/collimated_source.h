#pragma once
// A collimated source (a star, docs/model.md §1) from direction s at off-axis angle θ from the
// boresight +z and azimuth ψ about it: s = (sin θ cos ψ, sin θ sin ψ, cos θ); light travels along
// −s. Rays start uniformly on a disk normal to the beam, upstream of everything, that covers the
// projection of every given point (the mesh vertices, and the exit-aperture disk): each ray
// carries power E_in·disk_area/N.
#include <vector>

#include <Eigen/Core>

#include "core/random.h"
#include "raytrace/scene.h"

namespace stray::raytrace {

struct SourceDirection {
  double theta_rad = 0.0;
  double psi_rad = 0.0;
  // Unit vector towards the source.
  Eigen::Vector3d towards_source() const;
};

class CollimatedSource {
 public:
  // `points_m` must cover the geometry (their convex hull); the disk of radius `extra_disk_radius_m`
  // centred on the origin in the plane z = 0 (the exit aperture) is covered too.
  CollimatedSource(const SourceDirection& direction, const std::vector<Eigen::Vector3d>& points_m,
                   double extra_disk_radius_m);
  // A disk given explicitly: normal to `towards_source` (unit), centred at `centre_m`, radius
  // `radius_m`; the caller guarantees it lies upstream of, and covers, the geometry.
  CollimatedSource(const Eigen::Vector3d& towards_source, const Eigen::Vector3d& centre_m, double radius_m);

  const Eigen::Vector3d& travel_direction() const { return travel_; }
  double disk_area_m2() const;
  double disk_radius_m() const { return radius_m_; }
  Ray sample(Rng& rng) const;

 private:
  Eigen::Vector3d travel_, u_, v_, centre_m_;
  double radius_m_ = 0.0;
};

}  // namespace stray::raytrace
