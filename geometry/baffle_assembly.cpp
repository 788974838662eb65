// build_baffle: turns a BaffleSpec into walls, stops (vane_placement.h) and revolved solid parts.
#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "core/error.h"
#include "core/units.h"
#include "geometry/baffle_builder.h"
#include "geometry/solid_of_revolution.h"

namespace stray::geometry {

namespace {

using Profile = std::vector<Eigen::Vector2d>;

// A rectangle r ∈ [r0, r1], z ∈ [z0, z1], counter-clockwise in (r, z).
Profile ring_profile(double r0, double r1, double z0, double z1) {
  return {{r0, z0}, {r1, z0}, {r1, z1}, {r0, z1}};
}

// The corner p (between the neighbours a before and b after) rounded by an arc of `radius`
// tangent to both edges, as kArcSegments + 1 points from the tangent point on pa to the one on pb.
// Throws (naming `what`) when the tangent points do not fit on the edges (`room_a`, `room_b`: the
// lengths of pa and pb available to this corner).
constexpr int kArcSegments = 8;
Profile rounded_corner(const Eigen::Vector2d& a, const Eigen::Vector2d& p, const Eigen::Vector2d& b, double radius,
                       double room_a, double room_b, const std::string& what) {
  const Eigen::Vector2d u = (a - p).normalized(), v = (b - p).normalized();
  const double alpha = std::acos(std::clamp(u.dot(v), -1.0, 1.0));  // the corner's interior angle
  const double tangent = radius / std::tan(alpha / 2);
  if (tangent > room_a || tangent > room_b)
    throw_input_error("--set tip_radius_mm: {} does not fit the {} (its arcs need {} along each edge, the edges give {})",
                      fmt::format("{:.4g} mm", radius * kMToMm), what, fmt::format("{:.4g} mm", tangent * kMToMm),
                      fmt::format("{:.4g} mm", std::min(room_a, room_b) * kMToMm));
  const Eigen::Vector2d centre = p + radius / std::sin(alpha / 2) * (u + v).normalized();
  const Eigen::Vector2d ta = p + tangent * u - centre, tb = p + tangent * v - centre;
  const double a0 = std::atan2(ta.y(), ta.x());
  const double sweep = std::remainder(std::atan2(tb.y(), tb.x()) - a0, 2 * kPi);  // < π: through the corner
  Profile arc;
  for (int k = 0; k <= kArcSegments; ++k) {
    const double phi = a0 + sweep * k / kArcSegments;
    arc.emplace_back(centre + radius * Eigen::Vector2d(std::cos(phi), std::sin(phi)));
  }
  return arc;
}

// Knife-edge vane, counter-clockwise in (r, z): the edge at r_tip on the top face z_top, a land
// (a cylinder r = r_tip of height `land`, none when 0) down from it, the bevel down and out to the
// bottom face, the root at r_root. With tip_radius > 0 the edge's corners are arcs of that radius
// (one corner between the top face and the bevel without a land; two, at the ends of the land,
// with one), and the whole edge moves out or in so that its innermost point stays at r_tip: the
// aperture is the nominal one.
Profile knife_edge_profile(double r_tip, double r_root, double z_top, double thickness, double bevel_angle_rad,
                           double tip_radius, double land, const std::string& what) {
  const double bevel_width = (thickness - land) / std::tan(bevel_angle_rad);
  const Eigen::Vector2d top(r_tip, z_top), land_bottom(r_tip, z_top - land),
      bevel_bottom(r_tip + bevel_width, z_top - thickness), root_bottom(r_root, z_top - thickness), root_top(r_root, z_top);
  if (tip_radius <= 0) {
    if (land <= 0) return {top, bevel_bottom, root_bottom, root_top};
    return {top, land_bottom, bevel_bottom, root_bottom, root_top};
  }
  const double bevel_length = (bevel_bottom - land_bottom).norm(), face = r_root - r_tip;
  Profile tip;
  if (land <= 0) {
    tip = rounded_corner(root_top, top, bevel_bottom, tip_radius, face, bevel_length, what + "'s edge");
  } else {
    // The land's length is shared by its two arcs (in proportion to their needs).
    const double need_top = tip_radius, need_bottom = tip_radius / std::tan(0.5 * (kPi / 2 + bevel_angle_rad));
    if (need_top + need_bottom > land)
      throw_input_error("--set tip_land_mm: the {} mm land of the {} is shorter than its two {} mm tip arcs need ({} mm)",
                        land * kMToMm, what, tip_radius * kMToMm, (need_top + need_bottom) * kMToMm);
    tip = rounded_corner(root_top, top, land_bottom, tip_radius, face, land - need_bottom, what + "'s top edge");
    const Profile lower = rounded_corner(top, land_bottom, bevel_bottom, tip_radius, land - need_top, bevel_length,
                                         what + "'s lower edge");
    tip.insert(tip.end(), lower.begin(), lower.end());
  }
  double innermost = tip.front().x();
  for (const Eigen::Vector2d& q : tip) innermost = std::min(innermost, q.x());
  for (Eigen::Vector2d& q : tip) q.x() += r_tip - innermost;
  tip.push_back(bevel_bottom + Eigen::Vector2d(r_tip - innermost, 0.0));
  tip.push_back(root_bottom);
  tip.push_back(root_top);
  return tip;
}

std::string mm_text(double m) { return fmt::format("{:.3f} mm", m * kMToMm); }

}  // namespace

BaffleDesign build_baffle(const BaffleSpec& spec) {
  BaffleDesign d;
  d.spec = spec;
  const int n = spec.segments;
  const double w = spec.wall_m, L = spec.length_m, R = spec.radius_m, t = spec.vane_thickness_m;

  if (spec.preset == BafflePreset::tube) {
    d.mesh.parts.push_back(revolve_profile("tube", ring_profile(R, R + w, 0.0, L), n));
    d.walls.push_back({0.0, L, R});
    d.entrance_radius_m = R;
    return d;
  }

  VaneRules& rules = d.rules;
  rules.exit_radius_m = spec.exit_radius_m;
  rules.field_half_angle_rad = spec.field_half_angle_rad;
  rules.exclusion_angle_rad = spec.exclusion_angle_rad;
  rules.tip_clearance_m = spec.tip_clearance_m;
  rules.fixed_aperture_m = spec.vane_aperture_m;
  rules.polygon_factor = polygon_factor(n);
  rules.vane_thickness_m = t;
  rules.min_gap_m = spec.min_gap_m;
  const double bevel_width = t / std::tan(spec.bevel_angle_rad);

  if (spec.exit_radius_m >= R) throw_input_error("--set exit_radius_mm: {} is not inside the tube radius {}", mm_text(spec.exit_radius_m), mm_text(R));
  if (spec.tip_land_m >= t)
    throw_input_error("--set tip_land_mm: {} leaves no bevel on a {} vane", mm_text(spec.tip_land_m), mm_text(t));
  if (t >= L / 4) throw_input_error("--set vane_thickness_mm: {} is too thick for a {} baffle", mm_text(t), mm_text(L));

  // Entrance lip: its top face is the entrance plane.
  const double envelope_entrance = field_envelope_radius(rules, L);
  const double r_entrance = spec.entrance_radius_m.value_or(envelope_entrance + spec.tip_clearance_m);
  if (r_entrance < envelope_entrance)
    throw_input_error("--set entrance_radius_mm: {} is inside the field envelope at the entrance ({}): the lip would vignette",
                      mm_text(r_entrance), mm_text(envelope_entrance));
  d.entrance_radius_m = r_entrance;

  // Walls, fixed stops and the parts that do not depend on the vanes.
  double front_bottom_z = 0.0;  // two-stage: bottom of the front stage (top of the step)
  double front_radius = R;
  if (spec.preset == BafflePreset::vaned) {
    d.mesh.parts.push_back(revolve_profile("tube", ring_profile(R, R + w, 0.0, L - t / 2), n));
    d.walls.push_back({0.0, L - t, R});
  } else {
    const double Lm = L - spec.front_length_m;  // top of the main stage
    const double Rf = spec.front_radius_m;
    front_bottom_z = Lm;
    front_radius = Rf;
    if (spec.front_length_m >= L - 4 * t)
      throw_input_error("--set front_length_mm: {} leaves no main stage in a {} baffle", mm_text(spec.front_length_m), mm_text(L));
    if (Rf <= R + w + bevel_width)
      throw_input_error("--set front_radius_mm: {} must exceed radius_mm + wall_mm ({})", mm_text(Rf), mm_text(R + w + bevel_width));
    if (field_envelope_radius(rules, Lm) + spec.tip_clearance_m > R)
      throw_input_error("--set radius_mm: the main tube ({}) is inside the field envelope at the stage step ({})",
                        mm_text(R), mm_text(field_envelope_radius(rules, Lm) + spec.tip_clearance_m));
    // Main tube ends inside the step plate, whose hole is half a wall wider than the tube: the
    // tube's top edge (R, Lm − w/2) and the step's top edge (R + w/2, Lm) are both stops.
    d.mesh.parts.push_back(revolve_profile("tube", ring_profile(R, R + w, 0.0, Lm - w / 2), n));
    d.mesh.parts.push_back(revolve_profile("stage_step", ring_profile(R + w / 2, Rf + w / 2, Lm - w, Lm), n));
    d.mesh.parts.push_back(revolve_profile("front_tube", ring_profile(Rf, Rf + w, Lm - w, L - t / 2), n));
    d.walls.push_back({0.0, Lm - w / 2, R});
    d.walls.push_back({Lm - w / 2, Lm, R + w / 2});
    d.walls.push_back({Lm, L - t, Rf});
    d.stops.push_back({"tube", Lm - w / 2, R});
    d.stops.push_back({"stage_step", Lm, R + w / 2});
  }
  if (r_entrance + bevel_width >= front_radius)
    throw_input_error("--set radius_mm: the entrance aperture ({}) needs a wider {} than {}", mm_text(r_entrance),
                      spec.preset == BafflePreset::vaned ? "tube" : "front stage", mm_text(front_radius));
  d.mesh.parts.push_back(revolve_profile("entrance_lip",
      knife_edge_profile(r_entrance, front_radius + w / 2, L, t, spec.bevel_angle_rad, spec.tip_radius_m,
                         spec.tip_land_m, "entrance lip"), n));
  d.stops.insert(d.stops.begin(), Stop{"entrance_lip", L, r_entrance});

  // Vanes: the construction, or an even spacing for a given count.
  std::vector<Stop> vanes;
  if (spec.auto_vanes) {
    vanes = place_vanes(rules, d.walls, d.stops);
  } else {
    for (int k = 1; k <= spec.vane_count; ++k) {
      const double z = L - (L - t) * k / (spec.vane_count + 1);
      vanes.push_back({"vane_" + std::to_string(k), z, vane_aperture_radius(rules, z)});
    }
  }

  int front_count = 0, main_count = 0;
  for (Stop& v : vanes) {
    const bool in_front = spec.preset == BafflePreset::two_stage && v.z_m - t >= front_bottom_z - 1e-12;
    const double wall_r = in_front ? front_radius : R;
    if (spec.preset == BafflePreset::two_stage && !in_front && v.z_m > front_bottom_z - w - 1e-12)
      throw_input_error("--set vanes: {} at z = {} falls on the stage step", v.name, mm_text(v.z_m));
    if (v.radius_m < field_envelope_radius(rules, v.z_m))
      throw_input_error("--set vane_aperture_mm: {} is inside the field envelope ({}) at {} (z = {}): the vane would vignette",
                        mm_text(v.radius_m), mm_text(field_envelope_radius(rules, v.z_m)), v.name, mm_text(v.z_m));
    if (v.radius_m + bevel_width >= wall_r)
      throw_input_error("--set radius_mm: {} (aperture {} at z = {}) does not fit inside the wall radius {}", v.name,
                        mm_text(v.radius_m), mm_text(v.z_m), mm_text(wall_r));
    v.name = in_front ? "front_vane_" + std::to_string(++front_count) : "vane_" + std::to_string(++main_count);
    d.mesh.parts.push_back(revolve_profile(v.name, knife_edge_profile(v.radius_m, wall_r + w / 2, v.z_m, t,
                                                                      spec.bevel_angle_rad, spec.tip_radius_m,
                                                                      spec.tip_land_m, v.name), n));
    d.stops.push_back(v);
  }
  std::sort(d.stops.begin(), d.stops.end(), [](const Stop& a, const Stop& b) { return a.z_m > b.z_m; });
  return d;
}

}  // namespace stray::geometry
