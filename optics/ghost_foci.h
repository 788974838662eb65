#pragma once
// Two-bounce ghosts (docs/model.md §5): light reflected (Fresnel) back at surface j, then forward again at
// surface i < j, reaches the image side with a different focus. N surfaces make N(N−1)/2 pairs; the
// image plane (the detector) can be taken as one more reflecting surface, adding N pairs.
// Paraxial, collimated on-axis input, the signed-index convention of paraxial.h. A plane-parallel
// plate in a converging beam puts its ghost 2t/n before the image (the two extra passes add 2t/n of
// reduced path).
#include <cstddef>
#include <vector>

#include "optics/prescription.h"

namespace stray::optics {

struct GhostFocus {
  std::size_t first_reflection = 0;   // j: the later surface, met first (surfaces.size(): the image plane)
  std::size_t second_reflection = 0;  // i < j
  double focus_z_m = 0.0;                // z of the ghost's paraxial focus from the first vertex (±inf: collimated)
  double focus_from_image_plane_m = 0.0; // focus_z − image plane z (< 0: in front of the detector)
  // |y| at the image plane per unit entrance height: the ghost's blur radius per unit pupil radius.
  double image_height_ratio = 0.0;
};

// Every pair (i < j), ordered by j then i. InputError for a prescription with a mirror (a Fresnel
// ghost of a catadioptric path is not this simple sequence).
std::vector<GhostFocus> two_bounce_ghost_foci(const Prescription& lens, double wavelength_m,
                                              bool include_image_plane = false);

}  // namespace stray::optics
