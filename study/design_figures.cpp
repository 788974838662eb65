// One design evaluated (study/design_figures.h).
#include "study/design_figures.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.h"
#include "core/units.h"
#include "raytrace/scene.h"
#include "study/run_setup.h"

namespace stray::study {
namespace {

struct Extent {
  double length_m = 0, outer_radius_m = 0, area_m2 = 0;
};

Extent mesh_extent(const geometry::Mesh& mesh) {
  Extent e;
  double zmin = 1e300, zmax = -1e300;
  for (const auto& part : mesh.parts) {
    for (const auto& v : part.vertices_m) {
      zmin = std::min(zmin, v.z());
      zmax = std::max(zmax, v.z());
      e.outer_radius_m = std::max(e.outer_radius_m, std::hypot(v.x(), v.y()));
    }
    for (const auto& t : part.triangles) {
      const Eigen::Vector3d& a = part.vertices_m[t[0]];
      e.area_m2 += 0.5 * (part.vertices_m[t[1]] - a).cross(part.vertices_m[t[2]] - a).norm();
    }
  }
  if (zmax > zmin) e.length_m = zmax - zmin;
  return e;
}

}  // namespace

std::optional<Figure1s> continuous_required_elevation(const std::vector<AlbedoCase>& cases, double altitude_km,
                                                      double requirement_w_m2) {
  std::vector<const AlbedoCase*> row;
  for (const auto& c : cases)
    if (c.altitude_km == altitude_km) row.push_back(&c);
  if (row.size() < 2 || !(requirement_w_m2 > 0)) return std::nullopt;
  std::sort(row.begin(), row.end(), [](auto* a, auto* b) { return a->elevation_deg < b->elevation_deg; });
  const std::size_t n = row.size();
  // k: the lowest index from which every higher elevation meets the requirement.
  std::size_t k = n;
  while (k > 0 && row[k - 1]->exit.irradiance_w_m2 <= requirement_w_m2) --k;
  const std::size_t a = k == 0 ? 0 : k == n ? n - 2 : k - 1;  // the line through a and a + 1
  const AlbedoCase &ca = *row[a], &cb = *row[a + 1];
  auto ln = [](double e) { return std::log(std::max(e, 1e-300)); };
  const double la = ln(ca.exit.irradiance_w_m2), lb = ln(cb.exit.irradiance_w_m2), lr = std::log(requirement_w_m2);
  const double span = cb.elevation_deg - ca.elevation_deg;
  constexpr double lo = -90.0, hi = 90.0;  // elevations there are
  Figure1s f;
  if (!(la > lb)) {  // flat or rising: no line to follow; the bracket's upper end (or the zenith)
    f.value = k == 0 ? row.front()->elevation_deg : k == n ? hi : cb.elevation_deg;
    return f;
  }
  const double phi = ca.elevation_deg + (la - lr) / (la - lb) * span;
  f.value = std::clamp(phi, lo, hi);
  if (f.value != phi) return f;  // at the bound itself: no error to give
  // ∂φ/∂ln E_a = Δ(lr − lb)/(la − lb)², ∂φ/∂ln E_b = Δ(la − lr)/(la − lb)²; σ(ln E) = σ_E / E. The two
  // irradiances come through one PST curve and are positively correlated: the terms are added in
  // absolute value (full correlation, the larger bound), not in quadrature.
  const double d2 = (la - lb) * (la - lb);
  const double sa = ca.exit.irradiance_w_m2 > 0 ? ca.exit.error_w_m2 / ca.exit.irradiance_w_m2 : 0.0;
  const double sb = cb.exit.irradiance_w_m2 > 0 ? cb.exit.error_w_m2 / cb.exit.irradiance_w_m2 : 0.0;
  f.err = std::abs(span * (lr - lb) / d2 * sa) + std::abs(span * (la - lr) / d2 * sb);
  return f;
}

DesignFigures evaluate_design_figures(const Scenario& scenario, bool quick, std::uint64_t seed, const FigureNeeds& needs,
                                      const std::vector<AlbedoCase>& spectra) {
  const auto t0 = std::chrono::steady_clock::now();
  DesignFigures f;
  std::optional<RunSetup> setup;
  try {
    setup = setup_run(scenario, quick, seed);
  } catch (const InputError& e) {
    f.reason = e.what();
    return f;
  }
  f.valid = true;
  f.mesh = setup->mesh;
  const Extent e = mesh_extent(f.mesh);
  f.length_mm = e.length_m * kMToMm;
  f.outer_radius_mm = e.outer_radius_m * kMToMm;
  f.wall_area_cm2 = 0.5 * e.area_m2 * 1e4;
  f.azimuth_deg = setup->azimuths_deg.front();

  const raytrace::Scene scene(setup->mesh);
  f.exit_curve = trace_pst(*setup, scene, setup->exit_receiver, "pst exit");
  f.exit_table = to_pst_table(f.exit_curve, "exit");
  if (needs.focal) {
    f.focal_curve = trace_focal_pst(*setup, scene, "pst focal");
    f.focal_table = to_pst_table(f.focal_curve, "focal");
  }
  if (needs.albedo) {
    f.cases = spectra;
    convolve_cases(*setup, f.cases, f.exit_table, needs.focal ? f.focal_table : f.exit_table);
    for (const auto& c : f.cases) {
      if (c.exit.irradiance_w_m2 >= f.worst_exit.value) f.worst_exit = {c.exit.irradiance_w_m2, c.exit.error_w_m2};
      if (needs.focal && c.focal.irradiance_w_m2 >= f.worst_focal.value)
        f.worst_focal = {c.focal.irradiance_w_m2, c.focal.error_w_m2};
    }
    if (auto el = continuous_required_elevation(f.cases, needs.altitude_km, setup->requirement_w_m2)) f.elevation = *el;
  }
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return f;
}

Figure1s design_figure(const DesignFigures& f, const std::string& name, std::optional<double> at_deg) {
  if (name == "pst-exit" || name == "pst-focal") {
    const auto [v, err] = pst_at(name == "pst-exit" ? f.exit_table : f.focal_table, at_deg.value_or(0.0), f.azimuth_deg);
    return {v, err};
  }
  if (name == "exit") return f.worst_exit;
  if (name == "focal") return f.worst_focal;
  if (name == "elevation") return f.elevation;
  if (name == "length_mm") return {f.length_mm, 0};
  if (name == "outer_radius_mm") return {f.outer_radius_mm, 0};
  if (name == "wall_area_cm2") return {f.wall_area_cm2, 0};
  throw_input_error("design: unknown figure '{}'", name);
}

}  // namespace stray::study
