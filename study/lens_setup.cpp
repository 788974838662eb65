#include "study/lens_setup.h"

#include <cmath>

#include "core/units.h"
#include "optics/lens_file.h"
#include "raytrace/scene.h"
#include "raytrace/surface_scatter.h"
#include "study/pst_trace.h"

namespace stray::study {

LensSetup load_lens(const std::string& file, const raytrace::TracedLensOptions& options, double exit_radius_m) {
  LensSetup s;
  s.file = file;
  s.prescription = optics::read_lens_file(file);
  if (s.prescription.source.empty()) s.prescription.source = file;
  s.lens = raytrace::place_lens(s.prescription, options, exit_radius_m);
  return s;
}

void fit_lens_to_mask(LensSetup& lens, const geometry::FocalMask& mask, double exit_radius_m) {
  const auto b = mask.bounds_m();
  const double corner = std::hypot(std::max(std::abs(b[0]), std::abs(b[2])), std::max(std::abs(b[1]), std::abs(b[3])));
  if (corner < lens.lens.barrel_radius_m) return;
  raytrace::TracedLensOptions options = lens.lens.options;
  options.min_detector_radius_m = corner + options.clearance_m;
  lens.lens = raytrace::place_lens(lens.prescription, options, exit_radius_m);
}

std::vector<raytrace::MaterialRule> rules_with_lens_defaults(std::vector<raytrace::MaterialRule> rules) {
  for (const char* pattern : {"lens_edge_*", "lens_mount_*", "stop", "barrel"}) {
    const std::string text = std::string(pattern) + "=" + kLensPartMaterial;
    rules.push_back(raytrace::parse_material_rule(text, "the lens's default materials"));
  }
  return rules;
}

FocalScene focal_scene_with_lens(const geometry::Mesh& baffle, const LensSetup& lens,
                                 const std::vector<raytrace::MaterialRule>& rules) {
  FocalScene f;
  geometry::Mesh mesh = baffle;
  f.first_lens_part = mesh.parts.size();
  for (const auto& part : lens.lens.mechanics.parts) mesh.parts.push_back(part);
  f.scene = std::make_unique<raytrace::Scene>(mesh, lens.lens.surfaces);
  f.rules = rules_with_lens_defaults(rules);
  return f;
}

TraceProblem trace_problem(const geometry::Mesh& mesh, const std::vector<raytrace::MaterialRule>& rules,
                           const raytrace::Receiver& receiver, const LensSetup* lens,
                           const raytrace::Scene* baffle_scene) {
  TraceProblem t;
  if (lens) {
    FocalScene focal = focal_scene_with_lens(mesh, *lens, rules);
    t.scene = std::move(focal.scene);
    t.problem = pst_problem(*t.scene, focal.rules, receiver, focal.first_lens_part);
    return t;
  }
  if (!baffle_scene) {
    t.scene = std::make_unique<raytrace::Scene>(mesh);
    baffle_scene = t.scene.get();
  }
  t.problem = pst_problem(*baffle_scene, rules, receiver);
  return t;
}

nlohmann::json traced_lens_json(const LensSetup& lens) {
  const raytrace::TracedLens& l = lens.lens;
  nlohmann::json traced = nlohmann::json::array();
  for (const auto& surface : l.surfaces) traced.push_back(surface.name);
  return {{"file", lens.file},
          {"name", l.name},
          {"wavelength_nm", l.options.wavelength_m * 1e9},
          {"efl_mm", l.efl_m * kMToMm},
          {"bfl_mm", l.bfl_m * kMToMm},
          {"image_plane", raytrace::image_plane_name(l.options)},
          {"image_defocus_mm", l.image_defocus_m * kMToMm},
          {"first_vertex_z_mm", l.first_vertex_z_m * kMToMm},
          {"detector_z_mm", l.detector_z_m * kMToMm},
          {"detector_reflectance", l.options.detector_reflectance},
          {"barrel_radius_mm", l.barrel_radius_m * kMToMm},
          {"traced_surfaces", traced},
          {"surface_scatter", surface_scatter_json(l)}};
}

nlohmann::json surface_scatter_json(const raytrace::TracedLens& lens) {
  nlohmann::json out = nlohmann::json::array();
  const Eigen::Vector3d normal(0, 0, -1);
  for (const auto& s : lens.surfaces) {
    if (!s.scatter) continue;
    out.push_back({{"surface", s.name},
                   {"model", s.scatter->description},
                   {"tis_transmitted_normal", s.scatter->transmitted.tis(normal)},
                   {"tis_reflected_normal", s.scatter->reflected_above.tis(normal)},
                   {"absorbed", s.scatter->transmitted.absorbed()}});
  }
  return out;
}

raytrace::Receiver lens_receiver(const LensSetup& lens, double exit_radius_m, const geometry::FocalMask& mask) {
  return raytrace::Receiver::traced_lens(exit_radius_m, lens.lens.efl_m, mask, lens.lens.geometry);
}

nlohmann::json lens_scatter_json(const raytrace::LensScatter* scatter) {
  if (!scatter) return {{"model", "none"}, {"tis_normal", 0.0}, {"specular_transmittance_normal", 1.0},
                        {"terms", nlohmann::json::array()}};
  const Eigen::Vector3d normal(0, 0, -1);
  nlohmann::json terms = nlohmann::json::array();
  for (std::size_t i = 0; i < scatter->term_count(); ++i) {
    const auto& t = scatter->term(i);
    terms.push_back({{"term", t.description}, {"tis_normal", t.total(0.0)}, {"absorbed_normal", t.absorbed}});
  }
  return {{"model", scatter->description()},
          {"tis_normal", scatter->tis(normal)},
          {"specular_transmittance_normal", scatter->specular_transmittance(normal)},
          {"terms", terms}};
}

}  // namespace stray::study
