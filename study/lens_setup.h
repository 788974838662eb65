#pragma once
// The traced lens of a run (`stray pst --lens`, `[optics] model = "lens"`): the prescription read
// from its file (TOML or .zmx), placed behind the baffle's exit disk (raytrace/traced_lens.h), and
// the focal scene that traces it: the baffle's mesh parts, then the lens's mechanical parts, then
// its optical surfaces and the detector (raytrace/scene.h). The exit-aperture PST keeps the
// baffle-only scene, so its numbers do not depend on the lens.
//
// Materials: the user's rules first (first match wins), then the lens's defaults for whatever they
// leave unmatched: ground, blackened element edges and black anodised mounts, stop and barrel,
// all Lambertian with ρ = 0.05 (kLensPartMaterial; a typical black-anodised aluminium and
// blackened-edge figure, stated in docs/model.md §5).
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "geometry/focal_mask.h"
#include "geometry/mesh.h"
#include "optics/prescription.h"
#include "raytrace/material_map.h"
#include "raytrace/pst_problem.h"
#include "raytrace/traced_lens.h"

namespace stray::study {

inline constexpr const char* kLensPartMaterial = "lambertian:0.05";

struct LensSetup {
  std::string file;
  optics::Prescription prescription;
  raytrace::TracedLens lens;
};

// InputError naming the file for an unreadable or untraceable lens.
LensSetup load_lens(const std::string& file, const raytrace::TracedLensOptions& options, double exit_radius_m);

// The detector mask (built at the lens's EFL) must lie on the detector: when its farthest corner
// reaches beyond the barrel (radius = widest element or exit disk + clearance), the lens is placed
// again with a barrel and detector that reach the corner + the clearance. Call before building the
// focal scene or the receiver.
void fit_lens_to_mask(LensSetup& lens, const geometry::FocalMask& mask, double exit_radius_m);

// The rules of a focal scene with the lens: `rules`, then the lens-part defaults.
std::vector<raytrace::MaterialRule> rules_with_lens_defaults(std::vector<raytrace::MaterialRule> rules);

// The baffle, the lens's mechanical parts, its optical surfaces: one Embree scene.
struct FocalScene {
  std::unique_ptr<raytrace::Scene> scene;
  std::size_t first_lens_part = 0;  // = the baffle's part count
  std::vector<raytrace::MaterialRule> rules;
};
FocalScene focal_scene_with_lens(const geometry::Mesh& baffle, const LensSetup& lens,
                                 const std::vector<raytrace::MaterialRule>& rules);

// The placed lens as `stray pst --json` states it ({file, name, wavelength_nm, efl_mm, …}).
// The ideal lens's lumped scatter (raytrace/lens_scatter.h) for JSON outputs: {"model", "tis_normal",
// "specular_transmittance_normal", "terms": [{"term", "tis_normal", "absorbed_normal"}]}; model "none" when null.
nlohmann::json lens_scatter_json(const raytrace::LensScatter* scatter);
nlohmann::json traced_lens_json(const LensSetup& lens);
// The scatter of each traced surface that has one (raytrace/surface_scatter.h): a list of
// {surface, model, tis_transmitted_normal, tis_reflected_normal, absorbed}, TIS at normal incidence
// (reflected: on the object side).
nlohmann::json surface_scatter_json(const raytrace::TracedLens& lens);

// A traced problem on the baffle `mesh` with `rules` and `receiver`: through `lens`'s focal scene
// (above) when it is set, else on `baffle_scene`, or on a scene built here from `mesh` when that is
// null. problem.scene points into `scene` (when built here) or `baffle_scene`.
struct TraceProblem {
  std::unique_ptr<raytrace::Scene> scene;
  raytrace::PstProblem problem;
};
TraceProblem trace_problem(const geometry::Mesh& mesh, const std::vector<raytrace::MaterialRule>& rules,
                           const raytrace::Receiver& receiver, const LensSetup* lens,
                           const raytrace::Scene* baffle_scene = nullptr);

// The traced lens's receiver: the exit disk of radius exit_radius_m for next-event estimation, the
// mask (already built at the lens's EFL) on its detector.
raytrace::Receiver lens_receiver(const LensSetup& lens, double exit_radius_m, const geometry::FocalMask& mask);

}  // namespace stray::study
