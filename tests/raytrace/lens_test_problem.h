#pragma once
// Shared by the traced-lens tests: a PstProblem over a scene of mesh parts and a traced lens's
// optical surfaces, every mesh part `material` but the lens's mechanical parts (lens_*, barrel,
// stop: `lens_parts` when given), the optical surfaces absorbers in the material list (they are
// traced by their own interface physics).
#include <string>
#include <vector>

#include "raytrace/material_map.h"
#include "raytrace/pst_problem.h"

namespace stray::raytrace::test {

inline PstProblem lens_problem(const Scene& scene, const Receiver& receiver, const std::string& material,
                               std::size_t first_lens_part, const std::string& lens_parts = "") {
  PstProblem p;
  p.scene = &scene;
  std::vector<std::string> names(scene.part_names().begin(),
                                 scene.part_names().begin() + static_cast<std::ptrdiff_t>(scene.mesh_part_count()));
  std::vector<MaterialRule> rules;
  if (!lens_parts.empty())
    for (const char* pattern : {"lens_*", "barrel", "stop"})
      rules.push_back(parse_material_rule(std::string(pattern) + "=" + lens_parts, "test"));
  rules.push_back(parse_material_rule("*=" + material, "test"));
  p.materials = assign_materials(rules, names);
  for (std::size_t i = scene.mesh_part_count(); i < scene.part_count(); ++i)
    p.materials.emplace_back(AbsorberScatter{}, "optical surface");
  p.receiver = receiver;
  p.first_lens_part = first_lens_part;
  return p;
}

}  // namespace stray::raytrace::test
