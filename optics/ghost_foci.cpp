#include "optics/ghost_foci.h"

#include <cmath>
#include <limits>

#include "core/error.h"
#include "optics/paraxial.h"

namespace stray::optics {

std::vector<GhostFocus> two_bounce_ghost_foci(const Prescription& lens, double wavelength_m, bool include_image_plane) {
  if (lens.has_mirror())
    throw_input_error("{}: two-bounce ghost foci are computed for refracting lenses only (this one has a mirror)",
                      lens.source.empty() ? lens.name : lens.source);
  const std::size_t n_surfaces = lens.surfaces.size();
  const std::size_t n_reflectors = n_surfaces + (include_image_plane ? 1 : 0);
  const double z_image = lens.image_plane_z_m();
  // Reflectors: the surfaces, then (optionally) the image plane as a plane at z_image.
  auto z_of = [&](std::size_t k) { return k < n_surfaces ? lens.vertex_z_m(k) : z_image; };
  auto c_of = [&](std::size_t k) { return k < n_surfaces ? lens.surfaces[k].paraxial_curvature_per_m() : 0.0; };

  std::vector<GhostFocus> ghosts;
  for (std::size_t j = 1; j < n_reflectors; ++j) {
    for (std::size_t i = 0; i < j; ++i) {
      ParaxialRay ray{1.0, 0.0, 1.0, 0.0};
      // Forward to j, refracting at every surface before it.
      for (std::size_t k = 0; k < j; ++k) {
        ray.transfer_to(z_of(k));
        ray.refract(c_of(k), lens.index_after(k, wavelength_m));
      }
      ray.transfer_to(z_of(j));
      ray.refract(c_of(j), -ray.n);
      // Back to i: crossing surface k backwards enters the medium before it, running towards −z.
      for (std::size_t k = j - 1; k > i; --k) {
        ray.transfer_to(z_of(k));
        ray.refract(c_of(k), -lens.index_before(k, wavelength_m));
      }
      ray.transfer_to(z_of(i));
      ray.refract(c_of(i), -ray.n);
      // Forward again to the last surface.
      for (std::size_t k = i + 1; k < n_surfaces; ++k) {
        ray.transfer_to(z_of(k));
        ray.refract(c_of(k), lens.index_after(k, wavelength_m));
      }
      GhostFocus g;
      g.first_reflection = j;
      g.second_reflection = i;
      const double u = ray.u();
      g.focus_z_m = u != 0.0 ? ray.z_m - ray.y_m / u : std::numeric_limits<double>::infinity();
      g.focus_from_image_plane_m = g.focus_z_m - z_image;
      ray.transfer_to(z_image);
      g.image_height_ratio = std::abs(ray.y_m);
      ghosts.push_back(g);
    }
  }
  return ghosts;
}

}  // namespace stray::optics
