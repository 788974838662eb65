#pragma once
// Scatter on the surfaces of a traced lens (docs/model.md §5.5): each refracting surface of a
// prescription may carry a scatter model (its lens-file `scatter`, `roughness_nm` and
// `cleanliness_level` keys, or the run's `--surface-scatter` default), the grammar of the lumped
// model (raytrace/lens_scatter.h) without its SURFACES counts. At every crossing, the beam that
// leaves the surface specularly (refracted, or reflected: Fresnel, coating or total internal
// reflection) scatters a part of itself about its own direction:
//   - transmitted side: roughness TIS = (2π Δn σ cos θi/λ)², Δn = |n_below − n_above|; the
//     particles' diffraction, TIS = PAC, and PAC absorbed; abg and table BSDFs as given, in the
//     medium the light leaves into;
//   - reflected side: the same with Δn = 2 n (n the medium of the incident light: the mirror form of
//     MODEL.md §5 in that medium); particles and measured BSDFs as on the transmitted side.
// Each side's lobe lives in the direction cosines of the surface's tangent plane (the local frame
// of the surface normal at the point), centred on the specular direction of that side; the beam
// keeps 1 − TIS − absorbed unscattered. The TIS is relative to the side's own beam.
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "core/random.h"
#include "geometry/focal_mask.h"
#include "raytrace/lens_scatter.h"
#include "raytrace/optical_surface.h"
#include "raytrace/scatter_frame.h"

namespace stray::raytrace {

struct SurfaceScatter {
  std::string description;      // the model as stated
  LensScatter transmitted;      // the refracted beam
  LensScatter reflected_above;  // the beam reflected back up (light arriving from the +z side)
  LensScatter reflected_below;  // the beam reflected back down (light arriving from the −z side)

  // Null for "none". `context` names the file/surface/key in errors; tables are relative to base_dir.
  // A cemented (glass–glass) interface holds no particles: a cl term there is an InputError.
  static std::shared_ptr<const SurfaceScatter> parse(std::string_view text, std::string_view context, double wavelength_m,
                                                     const std::filesystem::path& base_dir, double index_above,
                                                     double index_below, bool cemented = false);
  // MODEL without its cl terms ("none" when nothing is left): a run-wide default on a cemented interface.
  static std::string without_particles(std::string_view text);
  const LensScatter& side(bool reflected, bool from_above) const {
    return !reflected ? transmitted : from_above ? reflected_above : reflected_below;
  }
};

// One side of an event at a surface with scatter: the light arrives travelling along d_in and
// leaves specularly along d_out. The frame's z points against d_out's hemisphere (so d_out is
// "down" in it, the convention of LensScatter); `in` is centred on d_out with the TIS at d_in's
// incidence; `specular` the fraction that leaves unscattered.
struct ScatterSide {
  const LensScatter* model = nullptr;
  Frame frame{Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
  LensScatter::Incident in;
  double specular = 1.0;
};
ScatterSide scatter_side(const OpticalSurface& surface, const Eigen::Vector3d& point, const Eigen::Vector3d& d_in,
                         const Eigen::Vector3d& d_out, bool reflected);

// Aiming scattered light at the mask (the forward estimator's next-event technique at a lens
// surface): a uniform point m of the mask, the direction whose paraxial image through the rest of
// the lens is m (u = (m − field_a·y)/field_b_m, d ∝ (u, −1)), density
//     pdf_ω = field_b_m² / (A_mask cos³θ),  cos θ = −d_z,
// for a direction whose paraxial image falls inside the mask (0 elsewhere). It is a proposal only:
// the connection is traced exactly. None for a surface the detector is (nearly) conjugate to.
struct FieldLink {
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  double pdf_sr = 0.0;
  bool valid = false;
};
bool aims_at_field(const OpticalSurface& surface);
FieldLink sample_field(const OpticalSurface& surface, const geometry::FocalMask& mask, const Eigen::Vector3d& point,
                       Rng& rng);
double field_pdf(const OpticalSurface& surface, const geometry::FocalMask& mask, const Eigen::Vector3d& point,
                 const Eigen::Vector3d& d);

}  // namespace stray::raytrace
