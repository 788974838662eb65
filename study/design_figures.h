#pragma once
// One design evaluated: the scenario set up (the baffle generated or imported), its exit PST curve
// (and focal curve when a figure needs it) traced with the scenario's estimator and seed, the
// albedo cases convolved when a figure needs them, and every figure a design objective or
// constraint can name, each with its 1σ:
//   pst-exit@θ, pst-focal@θ   PST at θ (the scenario's first azimuth), interpolated on the curve
//   exit, focal               the worst Earth-albedo irradiance over the albedo cases [W/m²]
//   elevation                 the lowest mounting elevation φ meeting albedo.requirement_w_m2 at
//                             the exit at one altitude, continuous: log E_exit interpolated
//                             linearly in φ between the grid elevations that bracket the
//                             requirement; below the grid's lowest elevation when all meet it
//                             (extrapolated from the two lowest), above its highest when none
//                             does (extrapolated from the two highest), within ±90°. Its 1σ
//                             propagates the 1σ of the two E_exit values used, taken as fully
//                             correlated (they come through one PST curve): |∂φ/∂a|σa + |∂φ/∂b|σb.
//   length_mm, outer_radius_mm, wall_area_cm2   the mesh's extent along z, its largest distance
//                             from the axis, half its surface area (mass proxy)
// The same seed gives the same paths to every design (common random numbers), so two designs
// differ by their geometry, not their draws, as far as their paths agree.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "albedo/pst_table.h"
#include "geometry/mesh.h"
#include "raytrace/pst_problem.h"
#include "study/chain.h"
#include "study/scenario.h"

namespace stray::study {

struct FigureNeeds {
  bool focal = false;   // trace the focal curve
  bool albedo = false;  // convolve the albedo cases
  double altitude_km = 0;  // of the elevation figure
};

struct Figure1s {
  double value = 0, err = 0;
};

struct DesignFigures {
  bool valid = false;
  std::string reason;  // invalid: the set-up's reason (the builder refused the geometry)
  geometry::Mesh mesh;
  double length_mm = 0, outer_radius_mm = 0, wall_area_cm2 = 0;
  raytrace::PstCurve exit_curve, focal_curve;
  albedo::PstTable exit_table, focal_table;
  std::vector<AlbedoCase> cases;
  Figure1s worst_exit, worst_focal, elevation;
  double azimuth_deg = 0;
  double seconds = 0;  // wall time of the evaluation
};

// `spectra`: albedo_spectra of the base set-up (the cases do not depend on the design); may be
// empty when needs.albedo is false. An InputError of the set-up makes the design invalid.
DesignFigures evaluate_design_figures(const Scenario& scenario, bool quick, std::uint64_t seed, const FigureNeeds& needs,
                                      const std::vector<AlbedoCase>& spectra);

// A figure by name ("pst-exit", "pst-focal" with at_deg; "exit", "focal", "elevation",
// "length_mm", "outer_radius_mm", "wall_area_cm2").
Figure1s design_figure(const DesignFigures& f, const std::string& name, std::optional<double> at_deg);

// The continuous required elevation (see the header) from the cases at one altitude.
std::optional<Figure1s> continuous_required_elevation(const std::vector<AlbedoCase>& cases, double altitude_km,
                                                      double requirement_w_m2);

}  // namespace stray::study
