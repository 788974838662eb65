#include "study/pst_trace.h"

#include "core/error.h"
#include "core/units.h"

namespace stray::study {

raytrace::PstProblem pst_problem(const raytrace::Scene& scene, const std::vector<raytrace::MaterialRule>& rules,
                                 const raytrace::Receiver& receiver, std::size_t first_lens_part) {
  raytrace::PstProblem problem;
  problem.scene = &scene;
  // Mesh parts by the rules; optical surfaces (a traced lens's, raytrace/traced_lens.h) act by
  // their own physics and take no rule.
  const std::vector<std::string>& names = scene.part_names();
  problem.materials = raytrace::assign_materials(
      rules, std::vector<std::string>(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(scene.mesh_part_count())));
  for (std::size_t i = scene.mesh_part_count(); i < scene.part_count(); ++i)
    problem.materials.emplace_back(raytrace::AbsorberScatter{}, "optical surface");
  problem.receiver = receiver;
  problem.first_lens_part = first_lens_part;
  return problem;
}

std::vector<raytrace::SourceDirection> source_directions(const std::vector<double>& angles_deg,
                                                         const std::vector<double>& azimuths_deg) {
  std::vector<raytrace::SourceDirection> directions;
  directions.reserve(angles_deg.size() * azimuths_deg.size());
  for (double theta : angles_deg)
    for (double psi : azimuths_deg) directions.push_back({deg_to_rad(theta), deg_to_rad(psi)});
  return directions;
}

void label_points(raytrace::PstCurve& curve, const std::vector<double>& angles_deg,
                  const std::vector<double>& azimuths_deg) {
  STRAY_CHECK(curve.points.size() == angles_deg.size() * azimuths_deg.size());
  const std::size_t n_psi = azimuths_deg.size();
  for (std::size_t i = 0; i < curve.points.size(); ++i) {
    curve.points[i].theta_deg = angles_deg[i / n_psi];
    curve.points[i].psi_deg = azimuths_deg[i % n_psi];
  }
}

}  // namespace stray::study
