#include "optics/lens_mechanics.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>

#include <Eigen/Geometry>

#include "core/error.h"
#include "core/units.h"
#include "geometry/solid_of_revolution.h"
#include "geometry/solid_of_revolution.h"

namespace stray::optics {
namespace {

constexpr int kSagSamples = 64;  // radii sampled per surface for its highest and lowest point

std::string where(const Prescription& lens) {
  if (!lens.source.empty()) return lens.source;
  return lens.name.empty() ? std::string("lens") : lens.name;
}

double semi_diameter(const Prescription& lens, std::size_t i) {
  const Surface& s = lens.surfaces.at(i);
  if (!s.semi_diameter_m)
    throw_input_error("{}: surface {} has no semi-diameter: the traced lens needs every clear aperture "
                      "(DIAM in a .zmx, semi_diameter_mm in a TOML lens)", where(lens), i + 1);
  return *s.semi_diameter_m;
}

// Lens-frame t of surface i at radius r; InputError when r is beyond the conic's domain.
double axial_t(const Prescription& lens, std::size_t i, double r_m) {
  const double sag = lens.surfaces[i].sag_m(r_m);
  if (!std::isfinite(sag))
    throw_input_error("{}: surface {}: semi-diameter {:.4g} mm lies beyond the surface's sag domain", where(lens), i + 1,
                      r_m * kMToMm);
  return lens.vertex_z_m(i) + sag;
}

// Smallest and largest t of surface i over r in [0, SD].
std::pair<double, double> axial_range(const Prescription& lens, std::size_t i) {
  const double sd = semi_diameter(lens, i);
  double lo = INFINITY, hi = -INFINITY;
  for (int k = 0; k <= kSagSamples; ++k) {
    const double t = axial_t(lens, i, sd * k / kSagSamples);
    lo = std::min(lo, t), hi = std::max(hi, t);
  }
  return {lo, hi};
}

// Builds a part of rings (N vertices at azimuths 2πk/N) joined by quad strips.
class RingPart {
 public:
  RingPart(std::string name, int segments) : n_(static_cast<std::uint32_t>(segments)) { part_.name = std::move(name); }

  // A ring whose vertices lie at radius r_vertex_m (the caller applies any polygon factor).
  std::uint32_t ring(double r_vertex_m, double z_m) {
    const auto first = static_cast<std::uint32_t>(part_.vertices_m.size());
    for (std::uint32_t k = 0; k < n_; ++k) {
      const double phi = 2.0 * kPi * k / n_;
      part_.vertices_m.emplace_back(r_vertex_m * std::cos(phi), r_vertex_m * std::sin(phi), z_m);
    }
    return first;
  }

  // The strip between rings a and b, wound so that its normal has a positive component along
  // (normal_r, normal_z) in the (r, z) half-plane.
  void strip(std::uint32_t a, std::uint32_t b, double normal_r, double normal_z) {
    const Eigen::Vector3d& a0 = part_.vertices_m[a];
    const Eigen::Vector3d& a1 = part_.vertices_m[a + 1];
    const Eigen::Vector3d& b1 = part_.vertices_m[b + 1];
    const double phi_mid = kPi / n_;
    const Eigen::Vector3d wanted(normal_r * std::cos(phi_mid), normal_r * std::sin(phi_mid), normal_z);
    const bool keep = (a1 - a0).cross(b1 - a0).dot(wanted) > 0.0;
    for (std::uint32_t k = 0; k < n_; ++k) {
      const std::uint32_t k1 = (k + 1) % n_;
      const std::uint32_t va = a + k, vb = a + k1, vc = b + k1, vd = b + k;
      if (keep) {
        part_.triangles.push_back({va, vb, vc});
        part_.triangles.push_back({va, vc, vd});
      } else {
        part_.triangles.push_back({va, vc, vb});
        part_.triangles.push_back({va, vd, vc});
      }
    }
  }

  geometry::Part take() { return std::move(part_); }

 private:
  std::uint32_t n_;
  geometry::Part part_;
};

}  // namespace

double first_vertex_z_for_gap(const Prescription& lens, double gap_m) {
  if (lens.surfaces.empty()) throw_input_error("{}: the lens has no surfaces", where(lens));
  const double sd = semi_diameter(lens, 0);
  double lowest_sag = 0.0;
  for (int k = 0; k <= kSagSamples; ++k) lowest_sag = std::min(lowest_sag, axial_t(lens, 0, sd * k / kSagSamples));
  return -gap_m + lowest_sag;
}

std::vector<LensElement> lens_elements(const Prescription& lens) {
  if (lens.has_mirror()) throw_input_error("{}: the lens has a mirror: a catadioptric lens is not traced yet", where(lens));
  for (std::size_t i = 0; i < lens.surfaces.size(); ++i) semi_diameter(lens, i);
  std::vector<LensElement> out;
  const std::size_t n = lens.surfaces.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (lens.surfaces[i].material.kind != MaterialKind::glass) continue;
    std::size_t j = i;
    while (j < n && lens.surfaces[j].material.kind == MaterialKind::glass) ++j;
    if (j == n)
      throw_input_error("{}: the glass after surface {} runs on to the image plane: the last surface must be followed by air",
                        where(lens), i + 1);
    LensElement e{i, j, 0.0};
    for (std::size_t k = i; k <= j; ++k) e.edge_radius_m = std::max(e.edge_radius_m, *lens.surfaces[k].semi_diameter_m);
    out.push_back(e);
    i = j;
  }
  return out;
}

geometry::Mesh lens_mechanics_mesh(const Prescription& lens, const LensPlacement& placement, int segments) {
  STRAY_CHECK(segments >= 3);
  const std::string at = where(lens);
  const std::vector<LensElement> elements = lens_elements(lens);
  const double z0 = placement.first_vertex_z_m, rb = placement.barrel_radius_m;
  auto sensor_z = [z0](double t) { return z0 - t; };
  if (!(placement.top_z_m > placement.bottom_z_m))
    throw_input_error("{}: the barrel top at z = {:.4f} mm must lie above its bottom at {:.4f} mm", at,
                      placement.top_z_m * kMToMm, placement.bottom_z_m * kMToMm);

  for (const LensElement& el : elements) {
    const std::size_t f = el.first_surface, b = el.last_surface;
    const double edge_m =
        axial_t(lens, b, *lens.surfaces[b].semi_diameter_m) - axial_t(lens, f, *lens.surfaces[f].semi_diameter_m);
    if (edge_m < 0.0)
      throw_input_error("{}: the element of surfaces {} to {} has a negative edge thickness of {:.4f} mm (the front rim "
                        "lies behind the back rim)", at, f + 1, b + 1, edge_m * kMToMm);
  }
  // The lens must fit inside the barrel: every optical cap between its bottom and top.
  for (std::size_t i = 0; i < lens.surfaces.size(); ++i) {
    const auto [t_lo, t_hi] = axial_range(lens, i);
    if (sensor_z(t_hi) < placement.bottom_z_m)
      throw_input_error("{}: surface {} reaches z = {:.4f} mm, below the barrel bottom (the detector plane) at {:.4f} mm",
                        at, i + 1, sensor_z(t_hi) * kMToMm, placement.bottom_z_m * kMToMm);
    if (sensor_z(t_lo) > placement.top_z_m)
      throw_input_error("{}: surface {} reaches z = {:.4f} mm, above the barrel top at {:.4f} mm", at, i + 1,
                        sensor_z(t_lo) * kMToMm, placement.top_z_m * kMToMm);
  }

  geometry::Mesh mesh;
  std::vector<double> barrel_planes_z{placement.top_z_m, placement.bottom_z_m};
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const LensElement& el = elements[e];
    const std::size_t f = el.first_surface, b = el.last_surface;
    const double rho = el.edge_radius_m, sd_f = *lens.surfaces[f].semi_diameter_m, sd_b = *lens.surfaces[b].semi_diameter_m;
    const double t_f = axial_t(lens, f, sd_f), t_b = axial_t(lens, b, sd_b);
    if (!(rb > rho))
      throw_input_error("{}: the barrel radius {:.4f} mm must be larger than the edge radius {:.4f} mm of the element of "
                        "surfaces {} to {}", at, rb * kMToMm, rho * kMToMm, f + 1, b + 1);
    const double z_top = sensor_z(t_f), z_bottom = sensor_z(t_b);
    const std::string k = std::to_string(e + 1);

    // The ground edge: front flat, cylinder, back flat, sharing their rings.
    RingPart edge("lens_edge_" + k, segments);
    const std::uint32_t top_outer = edge.ring(rho, z_top);
    const std::uint32_t bottom_outer = z_bottom < z_top ? edge.ring(rho, z_bottom) : top_outer;
    if (bottom_outer != top_outer) edge.strip(top_outer, bottom_outer, 1.0, 0.0);
    if (sd_f < rho) edge.strip(edge.ring(sd_f, z_top), top_outer, 0.0, 1.0);
    if (sd_b < rho) edge.strip(edge.ring(sd_b, z_bottom), bottom_outer, 0.0, -1.0);
    mesh.parts.push_back(edge.take());

    // The mounts: annuli from the edge radius to the barrel at the top and bottom edge planes.
    RingPart mount("lens_mount_" + k, segments);
    mount.strip(mount.ring(rho, z_top), mount.ring(rb, z_top), 0.0, 1.0);
    if (z_bottom < z_top) mount.strip(mount.ring(rho, z_bottom), mount.ring(rb, z_bottom), 0.0, -1.0);
    mesh.parts.push_back(mount.take());
    barrel_planes_z.push_back(z_top);
    barrel_planes_z.push_back(z_bottom);
  }

  // An air-to-air stop: an opaque annulus with a circumscribed hole (never narrower than its SD).
  const std::size_t s = lens.stop_index();
  const bool in_element = std::any_of(elements.begin(), elements.end(),
                                      [s](const LensElement& el) { return el.first_surface <= s && s <= el.last_surface; });
  if (!in_element && !lens.surfaces.empty()) {
    const double sd = *lens.surfaces[s].semi_diameter_m, hole = sd * geometry::polygon_factor(segments);
    if (!(rb > hole))
      throw_input_error("{}: the barrel radius {:.4f} mm must be larger than the stop's semi-diameter {:.4f} mm (surface {})",
                        at, rb * kMToMm, sd * kMToMm, s + 1);
    const double z = sensor_z(axial_t(lens, s, sd));
    RingPart stop("stop", segments);
    stop.strip(stop.ring(hole, z), stop.ring(rb, z), 0.0, 1.0);
    mesh.parts.push_back(stop.take());
    barrel_planes_z.push_back(z);
  }

  // The barrel, with a ring at every plane a mount or the stop meets it, from the top down.
  std::sort(barrel_planes_z.begin(), barrel_planes_z.end(), std::greater<>());
  barrel_planes_z.erase(std::unique(barrel_planes_z.begin(), barrel_planes_z.end()), barrel_planes_z.end());
  RingPart barrel("barrel", segments);
  std::uint32_t above = barrel.ring(rb, barrel_planes_z.front());
  if (placement.top_hole_radius_m > 0.0) {
    const double hole = placement.top_hole_radius_m * geometry::polygon_factor(segments);
    if (!(hole < rb))
      throw_input_error("{}: the barrel radius {:.4f} mm must be larger than the exit disk's {:.4f} mm", at, rb * kMToMm,
                        placement.top_hole_radius_m * kMToMm);
    barrel.strip(barrel.ring(hole, placement.top_z_m), above, 0.0, 1.0);
  }
  for (std::size_t i = 1; i < barrel_planes_z.size(); ++i) {
    const std::uint32_t below = barrel.ring(rb, barrel_planes_z[i]);
    barrel.strip(above, below, -1.0, 0.0);
    above = below;
  }
  mesh.parts.push_back(barrel.take());
  return mesh;
}

}  // namespace stray::optics
