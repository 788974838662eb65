#pragma once
// The mechanical parts of a refracting lens as triangle-mesh parts in the sensor frame (z against
// the light: the baffle above z = 0, the lens below): the ground cylindrical edge of each glass
// element, the mounts that hold it in the barrel, an opaque stop and the barrel itself. The
// optical caps (each surface out to its semi-diameter SD) are traced analytically elsewhere; these
// parts close each element around them and block every path that misses the clear apertures.
//   Frames: a lens-frame axial coordinate t = vertex_z_m(i) + sag_i(r) (positive along the light)
//   sits at sensor z = first_vertex_z_m − t.
//   Element: a run of surfaces i..j with glass after i..j−1 and air after j (a cemented doublet is
//   one element of three surfaces); its edge radius ρ is the largest SD among them, its top edge
//   plane the front surface's rim (t_f = v_i + sag_i(SD_i)), its bottom the back surface's rim.
//   Circles are N-gons with vertices at azimuths 2πk/N ON the nominal circle (inscribed), so a flat
//   whose inner edge meets an optical cap overlaps the cap slightly and no ray slips between them,
//   and no part reaches beyond the barrel radius. The stop's hole is the exception: an aperture,
//   circumscribed (vertices at SD / cos(π/N)) as in solid_of_revolution.h, never narrower than SD.
//   Within a part, adjoining strips share their rings of vertices (watertight along shared edges);
//   the barrel has a ring at every mount and stop plane, so those parts meet it vertex to vertex.
//   Normals: lens_edge outward from the glass, mounts and stop facing up at a top plane and down at
//   a bottom plane (stop: up, towards the incoming light), barrel inward (towards the axis).
#include <cstddef>
#include <vector>

#include "geometry/mesh.h"
#include "optics/prescription.h"

namespace stray::optics {

struct LensPlacement {
  double first_vertex_z_m = 0.0;  // sensor-frame z of surface 1's vertex
  double barrel_radius_m = 0.0;   // inner radius of the barrel (> every element's edge radius)
  double top_z_m = 0.0;           // barrel top (the exit plane of the baffle, z = 0)
  double bottom_z_m = 0.0;        // barrel bottom (the detector plane), < every lens point
  // > 0: the barrel's top flange, an annulus from this radius (the baffle's exit disk) out to the
  // barrel at top_z_m, part of "barrel", so no light enters the barrel outside the exit disk.
  double top_hole_radius_m = 0.0;
};

// first_vertex_z_m such that every point of surface 1 within its semi-diameter lies at z <= −gap_m:
// z_v = −gap_m + min over r ≤ SD_1 of min(0, sag_1(r)) (= min(0, sag_1(SD_1)) for a monotonic sag:
// a concave first surface has its rim above its vertex). InputError when surface 1 has no SD.
double first_vertex_z_for_gap(const Prescription& lens, double gap_m);

// The glass elements in order from the object side. InputError when a surface has no
// semi-diameter, the lens has a mirror, or glass runs on to the image plane.
struct LensElement {
  std::size_t first_surface = 0, last_surface = 0;  // 0-based indices into lens.surfaces
  double edge_radius_m = 0.0;                       // the largest semi-diameter among its surfaces
};
std::vector<LensElement> lens_elements(const Prescription& lens);

// Parts, named for material rules, in this order:
//   "lens_edge_K" (K = 1.. per element): the cylinder at ρ from the top to the bottom edge plane,
//     plus the flat annulus from a front/back surface's own SD out to ρ where that SD < ρ;
//   "lens_mount_K": flat annuli from ρ out to the barrel radius at the element's top and bottom
//     edge planes (one annulus when the two planes coincide);
//   "stop": an annulus from the stop's SD to the barrel radius at its rim plane, only when the stop
//     (Prescription::stop_index) is an air-to-air surface, i.e. not part of an element;
//   "barrel": the cylinder at barrel_radius_m from top_z_m down to bottom_z_m, and its top flange
//     (an annulus from top_hole_radius_m, circumscribed like the stop's hole) when that is > 0.
// InputError (numbers in mm) for a negative edge thickness, a barrel radius not larger than every
// edge radius (and the stop's SD), a lens point above the top or below the bottom, and the errors
// of lens_elements.
geometry::Mesh lens_mechanics_mesh(const Prescription& lens, const LensPlacement& placement, int segments = 256);

}  // namespace stray::optics
