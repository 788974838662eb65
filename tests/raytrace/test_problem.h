#pragma once
// A PST problem for the raytrace tests: every part of `scene` gets one material, `receiver` receives.
#include <string>

#include "raytrace/material_map.h"
#include "raytrace/pst_problem.h"

namespace stray::raytrace::test {

inline PstProblem problem_for(const Scene& scene, const std::string& material, const Receiver& receiver) {
  PstProblem p;
  p.scene = &scene;
  p.materials = assign_materials({parse_material_rule("*=" + material, "test")}, scene.part_names());
  p.receiver = receiver;
  return p;
}

}  // namespace stray::raytrace::test
