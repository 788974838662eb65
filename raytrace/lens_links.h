#pragma once
// The two receiver-side next-event connections of a traced-lens path (raytrace/lens_path.cpp,
// docs/model.md §5.2): from a vertex inside the lens to a uniform point of the mask on the
// detector, and from any vertex to a uniform point of the lens's entrance surface. Each comes with
// the density of the direction it draws, for the balance heuristic against BSDF sampling.
#include <Eigen/Core>

#include "core/random.h"
#include "raytrace/receiver.h"
#include "raytrace/scene.h"

namespace stray::raytrace {

// Next-event estimation from a vertex p inside the lens (below the top of its first surface, above
// the detector: barrel, mounts, edges): a uniform point of the mask and a shadow ray to it (lens
// surfaces in the way occlude it), G = cos θ_d·A_mask/r² (cos θ_d at the detector).
struct DetectorLink {
  Eigen::Vector3d direction, target;
  double distance_m = 0.0, factor = 0.0;
  bool valid = false;
};
bool inside_lens(const Receiver& r, const Eigen::Vector3d& p);
DetectorLink sample_detector(const Receiver& r, const Eigen::Vector3d& p, Rng& rng);
// The solid-angle density of sample_detector(p) producing direction d.
double detector_pdf(const Receiver& r, const Eigen::Vector3d& p, const Eigen::Vector3d& d);

// Next-event estimation onto the lens's first surface (its entrance, traced from above): a point y
// uniform over the surface's projection on the z plane (the disk of its clear radius a), so
// dω = dA_proj·|cos θ_y|/(|n_z(y)|·r²) and pdf_ω = r²·|n_z(y)|/(|cos θ_y|·π a²).
struct EntranceLink {
  Eigen::Vector3d direction;
  double distance_m = 0.0, factor = 0.0;  // factor = 1/pdf_ω
  bool valid = false;
};
// The entrance surface's part: the first optical part, after the mesh parts.
inline int entrance_part(const Scene& scene) { return static_cast<int>(scene.mesh_part_count()); }
EntranceLink sample_entrance(const Scene& scene, const Eigen::Vector3d& p, Rng& rng);
// The density of sample_entrance(p) producing d, given that d first meets the entrance at distance t.
double entrance_pdf(const Scene& scene, const Eigen::Vector3d& p, const Eigen::Vector3d& d, double t);

}  // namespace stray::raytrace
