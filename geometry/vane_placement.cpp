#include "geometry/vane_placement.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/units.h"

namespace stray::geometry {

namespace {

constexpr double kScanStep_m = 2e-5;     // wall sampling step of the exposed-point search
constexpr double kHideMargin_m = 1e-6;   // each vane hides a little above the exposed point

double aperture_circumscribed(const VaneRules& rules, const Stop& s) { return s.radius_m * rules.polygon_factor; }

bool exposed(const VaneRules& rules, const std::vector<Stop>& stops, double z_m, double wall_radius_m) {
  // The N-gon wall lies between its inscribed and circumscribed radius: lit if lit at either,
  // visible judged at the inscribed radius (the smaller radius is the more visible one).
  const bool lit = wall_point_lit(rules, stops, z_m, wall_radius_m) ||
                   wall_point_lit(rules, stops, z_m, wall_radius_m * rules.polygon_factor);
  return lit && wall_point_visible(rules, stops, z_m, wall_radius_m);
}

}  // namespace

double field_envelope_radius(const VaneRules& rules, double z_m) {
  return rules.exit_radius_m + z_m * std::tan(rules.field_half_angle_rad);
}

double vane_aperture_radius(const VaneRules& rules, double z_m) {
  return rules.fixed_aperture_m ? *rules.fixed_aperture_m : field_envelope_radius(rules, z_m) + rules.tip_clearance_m;
}

bool wall_point_lit(const VaneRules& rules, const std::vector<Stop>& stops, double z_m, double wall_radius_m) {
  double lo = std::tan(rules.exclusion_angle_rad);  // T = tan θ range still open
  double hi = std::numeric_limits<double>::infinity();
  for (const Stop& s : stops) {
    if (s.z_m <= z_m) continue;
    const double depth_m = s.z_m - z_m;
    const double r = aperture_circumscribed(rules, s);
    lo = std::max(lo, (wall_radius_m - r) / depth_m);
    hi = std::min(hi, (wall_radius_m + r) / depth_m);
  }
  return lo < hi;
}

bool wall_point_visible(const VaneRules& rules, const std::vector<Stop>& stops, double z_m, double wall_radius_m) {
  const double a = rules.exit_radius_m;
  for (const Stop& s : stops) {
    if (s.z_m >= z_m || s.z_m <= 0.0) continue;
    if (-a + (wall_radius_m + a) * s.z_m / z_m >= aperture_circumscribed(rules, s)) return false;
  }
  return true;
}

std::optional<double> highest_exposed_wall_point(const VaneRules& rules, const std::vector<WallSection>& walls,
                                                 const std::vector<Stop>& stops) {
  std::optional<double> best;
  for (const WallSection& w : walls) {
    const auto samples = static_cast<long>(std::floor((w.z1_m - w.z0_m) / kScanStep_m));
    for (long k = 1; k < samples; ++k) {
      const double z = w.z1_m - static_cast<double>(k) * kScanStep_m;
      if (best && z <= *best) break;
      if (!exposed(rules, stops, z, w.radius_m)) continue;
      // Refine between the exposed sample and the one above it (not exposed).
      double lo = z, hi = z + kScanStep_m;
      for (int it = 0; it < 48; ++it) {
        const double mid = 0.5 * (lo + hi);
        (exposed(rules, stops, mid, w.radius_m) ? lo : hi) = mid;
      }
      best = lo;
      break;
    }
  }
  return best;
}

std::vector<Stop> place_vanes(const VaneRules& rules, const std::vector<WallSection>& walls,
                              const std::vector<Stop>& fixed_stops) {
  const double a = rules.exit_radius_m;
  const double pf = rules.polygon_factor;
  const double tan_alpha = std::tan(rules.field_half_angle_rad);
  const double spacing_m = rules.vane_thickness_m + rules.min_gap_m;
  std::vector<Stop> stops = fixed_stops;
  std::vector<Stop> vanes;
  while (const auto exposed_z = highest_exposed_wall_point(rules, walls, stops)) {
    const double target_m = *exposed_z + kHideMargin_m;
    double wall_radius_m = 0.0;
    for (const WallSection& w : walls)
      if (*exposed_z >= w.z0_m && *exposed_z <= w.z1_m) wall_radius_m = w.radius_m;
    // The line from the far exit edge (−a, 0) to (R_w, target) is at radius −a + (R_w + a) z/target
    // at height z; the vane hides the target when that reaches its (circumscribed) aperture.
    double z_m = 0.0;
    if (rules.fixed_aperture_m) {
      z_m = target_m * (pf * *rules.fixed_aperture_m + a) / (wall_radius_m + a);
    } else {
      const double denominator = (wall_radius_m + a) / target_m - pf * tan_alpha;
      if (denominator <= 0.0)
        throw_input_error("--set field_half_angle_deg: the field envelope reaches the wall; widen radius_mm");
      z_m = (a + pf * (a + rules.tip_clearance_m)) / denominator;
    }
    // A vane just above a fixed stop moves up clear of it (a higher vane hides more).
    for (std::size_t pass = 0; pass <= stops.size(); ++pass)
      for (const Stop& s : stops)
        if (s.z_m < z_m && z_m - s.z_m < spacing_m) z_m = s.z_m + spacing_m;
    const std::string name = "vane_" + std::to_string(vanes.size() + 1);
    for (const Stop& s : stops)
      if (s.z_m >= z_m && s.z_m - z_m < spacing_m)
        throw_input_error("--set exclusion_angle_deg / min_gap_mm: the construction needs {} at z = {:.3f} mm, closer "
                          "than {:.3f} mm (vane thickness + min_gap_mm) to {} at z = {:.3f} mm; lengthen the baffle "
                          "(length_mm), raise the exclusion angle or lower min_gap_mm",
                          name, z_m * kMToMm, spacing_m * kMToMm, s.name, s.z_m * kMToMm);
    if (z_m < spacing_m)
      throw_input_error("--set exclusion_angle_deg: the construction needs {} at z = {:.3f} mm, on the exit aperture; "
                        "lengthen the baffle (length_mm) or raise the exclusion angle",
                        name, z_m * kMToMm);
    if (static_cast<int>(vanes.size()) >= rules.max_vanes)
      throw_input_error("--set exclusion_angle_deg: more than {} vanes would be needed; lengthen the baffle or raise the "
                        "exclusion angle", rules.max_vanes);
    const double radius_m = vane_aperture_radius(rules, z_m);
    const double envelope_m = field_envelope_radius(rules, z_m);
    if (radius_m < envelope_m)
      throw_input_error("--set vane_aperture_mm: {:.3f} mm is inside the field envelope ({:.3f} mm) at {} (z = {:.3f} mm): "
                        "the vane would vignette the field", radius_m * kMToMm, envelope_m * kMToMm, name, z_m * kMToMm);
    vanes.push_back(Stop{name, z_m, radius_m});
    stops.push_back(vanes.back());
  }
  return vanes;
}

}  // namespace stray::geometry
