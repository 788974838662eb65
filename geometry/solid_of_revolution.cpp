#include "geometry/solid_of_revolution.h"

#include <cmath>

#include <Eigen/Geometry>

#include "core/error.h"
#include "core/units.h"

namespace stray::geometry {

double polygon_factor(int segments) { return 1.0 / std::cos(kPi / segments); }

Part revolve_profile(const std::string& name, const std::vector<Eigen::Vector2d>& profile_rz_m, int segments) {
  STRAY_CHECK(segments >= 3 && profile_rz_m.size() >= 3);
  const auto n = static_cast<std::uint32_t>(segments);
  const auto m = static_cast<std::uint32_t>(profile_rz_m.size());
  const double scale = polygon_factor(segments);
  Part part;
  part.name = name;
  part.vertices_m.reserve(std::size_t{n} * m);
  for (const auto& p : profile_rz_m) {
    STRAY_CHECK(p.x() > 0.0);
    for (std::uint32_t k = 0; k < n; ++k) {
      const double phi = 2.0 * kPi * k / n;
      part.vertices_m.emplace_back(scale * p.x() * std::cos(phi), scale * p.x() * std::sin(phi), p.y());
    }
  }
  auto id = [n](std::uint32_t ring, std::uint32_t k) { return ring * n + (k % n); };
  part.triangles.reserve(2 * std::size_t{n} * m);
  for (std::uint32_t i = 0; i < m; ++i) {
    const std::uint32_t j = (i + 1) % m;
    const Eigen::Vector2d edge = profile_rz_m[j] - profile_rz_m[i];
    // Outward normal of a counter-clockwise profile edge (dr, dz) is (dz, −dr); check the winding
    // of the first quad against it and use the same winding all the way round.
    const double phi_mid = kPi / n;
    const Eigen::Vector3d outward(edge.y() * std::cos(phi_mid), edge.y() * std::sin(phi_mid), -edge.x());
    const Eigen::Vector3d& a = part.vertices_m[id(i, 0)];
    const Eigen::Vector3d& b = part.vertices_m[id(i, 1)];
    const Eigen::Vector3d& c = part.vertices_m[id(j, 1)];
    const bool keep = (b - a).cross(c - a).dot(outward) > 0.0;
    for (std::uint32_t k = 0; k < n; ++k) {
      const std::uint32_t va = id(i, k), vb = id(i, k + 1), vc = id(j, k + 1), vd = id(j, k);
      if (keep) {
        part.triangles.push_back({va, vb, vc});
        part.triangles.push_back({va, vc, vd});
      } else {
        part.triangles.push_back({va, vc, vb});
        part.triangles.push_back({va, vd, vc});
      }
    }
  }
  return part;
}

}  // namespace stray::geometry
