#pragma once
// The design space of `stray design` (study/design.h): the free variables with their bounds, how
// each one is written into a scenario, where each one starts, and the constraints.
//
// Variables (`--vary KEY=MIN:MAX`):
//   a baffle generator key         length_mm, radius_mm, front_length_mm, bevel_angle_deg, vanes …
//                                  (baffle.set; `vanes` and `segments` are whole numbers)
//   reflectance:PATTERN            the parameter of the materials.assign rule PATTERN=lambertian:RHO
//                                  or PATTERN=mirror:R (e.g. reflectance:*=0.01:0.04)
//   cl_level, roughness_nm         the parameter of optics.lens_scatter's cl / roughness terms
// Constraints (`--constraint NAME<=LIMIT`): geometry of the generated baffle (length_mm,
// outer_radius_mm, wall_area_cm2: the mass proxy, half the mesh's surface area, i.e. the sheet
// area of its thin walls and plates) and any figure of the evaluation (pst-exit@DEG, pst-focal@DEG,
// exit, focal, elevation; see study/design_figures.h).
#include <optional>
#include <string>
#include <vector>

#include "study/scenario.h"

namespace stray::study {

struct DesignVariable {
  enum class Kind { generator, reflectance, optics };
  std::string key;      // as given: "length_mm", "reflectance:*", "cl_level"
  Kind kind = Kind::generator;
  std::string pattern;  // reflectance: the materials.assign pattern
  double min = 0, max = 0;
  bool integer = false;  // enumerated over [min, max], never rounded
  std::string unit;      // "mm", "deg", "count", "" …
};

// Parse `--vary KEY=MIN:MAX` against the scenario (the key exists and applies to its preset, the
// reflectance pattern is one of its rules, an optics key has an ideal-lens lens_scatter); throws
// InputError naming --vary and the key.
DesignVariable parse_design_variable(const std::string& text, const Scenario& base);

// The scenario with the variables at `values` (one per variable).
Scenario apply_design(const Scenario& base, const std::vector<DesignVariable>& vars, const std::vector<double>& values);

// The scenario's own value of each variable: baffle.set or the preset's default, the rule's
// parameter, the optics term's parameter. A generator key the scenario leaves `auto` has no value
// (the start design is then evaluated as the scenario gives it, and the optimiser starts at the
// middle of the bounds; `vanes = auto` starts at the classic construction's vane count).
struct DesignStart {
  std::optional<double> value;
  bool exact = false;  // writing `value` into the scenario gives the scenario's own design
};
std::vector<DesignStart> design_start(const Scenario& base, const std::vector<DesignVariable>& vars);

// `model` with the first parameter of each `term` set to `value` (the term appended when the
// model has none): "roughness:1,6+cl:300" with (cl, 500) gives "roughness:1,6+cl:500".
std::string with_term_parameter(const std::string& model, const std::string& term, double value);

struct DesignConstraint {
  std::string name;  // length_mm | outer_radius_mm | wall_area_cm2 | pst-exit@DEG | pst-focal@DEG | exit | focal | elevation
  double limit = 0;
  std::optional<double> at_deg;  // pst-*@DEG
  std::string unit;
  bool geometric() const { return name == "length_mm" || name == "outer_radius_mm" || name == "wall_area_cm2"; }
};

// Parse `--constraint NAME<=LIMIT`; throws InputError naming --constraint.
DesignConstraint parse_design_constraint(const std::string& text);

}  // namespace stray::study
