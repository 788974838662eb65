#pragma once
// A lens prescription (optics/prescription.h) placed behind the baffle's exit disk for tracing
// (docs/model.md §5): its refracting surfaces and the detector plane as exact optical surfaces
// (raytrace/optical_surface.h), and its mechanical parts (element edges, mounts, stop, barrel:
// optics/lens_mechanics.h) as mesh parts with materials like any baffle part.
//
// Placement in the sensor frame (light towards −z): every point of the first surface lies at
// least gap_m below the exit plane z = 0; the barrel runs from z = 0 down to the detector, its inner
// radius clearance_m beyond the larger of the exit radius and every element's edge radius. The
// detector plane (a disk of the barrel's radius) sits at the image plane of `image_plane`: the
// file's own (the last thickness), the paraxial focus, the best (RMS) focus on axis, or a given
// distance behind the last vertex. It absorbs what it does not reflect; it reflects specularly with
// `detector_reflectance`, so detector → lens → detector ghosts are traced.
// Surfaces between two equal media (air–air dummies and an air stop) are not traced (an air stop
// is the mesh part "stop"); a cemented interface is traced out to its element's edge radius, so
// no ray crosses from one glass into the other without meeting it.
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/mesh.h"
#include "optics/prescription.h"
#include "raytrace/optical_surface.h"
#include "raytrace/receiver.h"

namespace stray::raytrace {

enum class ImagePlane { file, paraxial, best_focus, distance };

struct TracedLensOptions {
  double wavelength_m = 550e-9;
  double gap_m = 1e-3;                   // exit plane to the first surface
  ImagePlane image_plane = ImagePlane::file;
  double image_distance_m = 0.0;         // ImagePlane::distance: from the last vertex
  double detector_reflectance = 0.03;    // a few percent: an AR-coated silicon detector
  double clearance_m = 1e-3;             // barrel inner radius beyond the largest element / exit disk
  double min_detector_radius_m = 0.0;    // the barrel and detector reach at least this far (the mask's corner)
  bool mechanics = true;                 // generate the mechanical parts (false: the user's mesh has them)
  // The scatter of every refracting surface whose lens file states none (raytrace/surface_scatter.h):
  // `--surface-scatter` / `[optics] surface_scatter`; tables relative to surface_scatter_dir.
  std::string surface_scatter = "none";
  std::string surface_scatter_context = "--surface-scatter";
  std::filesystem::path surface_scatter_dir;
};

// "file" | "paraxial" | "best-focus" | a distance in mm; InputError naming `context` otherwise.
void parse_image_plane(const std::string& text, const std::string& context, TracedLensOptions& options);
std::string image_plane_name(const TracedLensOptions& options);

struct TracedLens {
  std::string name;
  optics::Prescription prescription;     // as traced: missing semi-diameters filled in (place_lens)
  TracedLensOptions options;
  std::vector<OpticalSurface> surfaces;  // the refracting surfaces in order, then the detector
  geometry::Mesh mechanics;              // empty when options.mechanics is false
  double efl_m = 0.0, bfl_m = 0.0;       // paraxial, at options.wavelength_m
  double first_vertex_z_m = 0.0;         // sensor frame
  double detector_z_m = 0.0;             // sensor frame
  double image_defocus_m = 0.0;          // detector plane − paraxial image plane, along the light
  double barrel_radius_m = 0.0;
  // What the receiver needs of it (raytrace/receiver.h): the top of the first surface (its highest
  // point), the detector plane and reflectance.
  Receiver::LensGeometry geometry;

  // The detector (the last optical surface).
  const OpticalSurface& detector() const { return surfaces.back(); }
  bool scatters() const;  // some surface has a scatter model
};

// The paraxial transfer of every refracting surface to the detector (OpticalSurface::field_a,
// field_b_m): y–nu traces of the rays (y, u) = (1, 0) and (0, 1) from just below the surface.
void set_field_transfer(std::vector<OpticalSurface>& surfaces);

// InputError (naming the lens file) for a lens that cannot be traced: a mirror, a non-positive EFL,
// a detector in front of the last lens point, a reflectance outside [0, 1). A surface without a
// semi-diameter gets the paraxial automatic one: 1.05 × (|marginal height| + |chief height| at the
// file's largest field, none: on axis only).
TracedLens place_lens(const optics::Prescription& lens, const TracedLensOptions& options, double exit_radius_m);

}  // namespace stray::raytrace
