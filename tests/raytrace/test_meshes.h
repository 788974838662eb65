#pragma once
// Procedural meshes for the raytrace tests (sensor frame: boresight +z, exit plane z = 0).
#include <cmath>
#include <string>

#include "core/units.h"
#include "geometry/mesh.h"

namespace stray::raytrace::test {

// Open polygonal tube (no caps) with `facets` flat walls between z0 and z1, circumscribed about
// the circle of radius `inner_radius_m` (every facet's midline touches it), so a coaxial disk of
// that radius fits inside. Vertex i at angle 2πi/facets and radius inner_radius/cos(π/facets).
inline geometry::Part tube_part(const std::string& name, double inner_radius_m, double z0_m, double z1_m,
                                int facets) {
  geometry::Part part;
  part.name = name;
  const double rv = inner_radius_m / std::cos(kPi / facets);
  for (int i = 0; i < facets; ++i) {
    const double a = 2 * kPi * i / facets;
    part.vertices_m.emplace_back(rv * std::cos(a), rv * std::sin(a), z0_m);
    part.vertices_m.emplace_back(rv * std::cos(a), rv * std::sin(a), z1_m);
  }
  for (int i = 0; i < facets; ++i) {
    const auto b0 = static_cast<std::uint32_t>(2 * i), t0 = b0 + 1;
    const auto b1 = static_cast<std::uint32_t>(2 * ((i + 1) % facets)), t1 = b1 + 1;
    part.triangles.push_back({b0, b1, t1});
    part.triangles.push_back({b0, t1, t0});
  }
  return part;
}

// Flat annulus (inner radius 0 gives a disk fan with a centre vertex) in the plane z, as a
// polygon of `facets` sides circumscribed like tube_part; `facing_up` sets the winding (normal ±z).
inline geometry::Part annulus_part(const std::string& name, double inner_radius_m, double outer_radius_m, double z_m,
                                   int facets, bool facing_up) {
  geometry::Part part;
  part.name = name;
  const double k = 1.0 / std::cos(kPi / facets);
  auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    if (facing_up) part.triangles.push_back({a, b, c});
    else part.triangles.push_back({a, c, b});
  };
  if (inner_radius_m <= 0) {
    part.vertices_m.emplace_back(0.0, 0.0, z_m);
    for (int i = 0; i < facets; ++i) {
      const double a = 2 * kPi * i / facets;
      part.vertices_m.emplace_back(k * outer_radius_m * std::cos(a), k * outer_radius_m * std::sin(a), z_m);
    }
    for (int i = 0; i < facets; ++i)
      tri(0, static_cast<std::uint32_t>(1 + i), static_cast<std::uint32_t>(1 + (i + 1) % facets));
    return part;
  }
  for (int i = 0; i < facets; ++i) {
    const double a = 2 * kPi * i / facets;
    part.vertices_m.emplace_back(k * inner_radius_m * std::cos(a), k * inner_radius_m * std::sin(a), z_m);
    part.vertices_m.emplace_back(k * outer_radius_m * std::cos(a), k * outer_radius_m * std::sin(a), z_m);
  }
  for (int i = 0; i < facets; ++i) {
    const auto i0 = static_cast<std::uint32_t>(2 * i), o0 = i0 + 1;
    const auto i1 = static_cast<std::uint32_t>(2 * ((i + 1) % facets)), o1 = i1 + 1;
    tri(i0, o0, o1);
    tri(i0, o1, i1);
  }
  return part;
}

// Axis-aligned closed box [lo, hi] as one part (12 triangles, outward winding).
inline geometry::Part box_part(const std::string& name, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  geometry::Part part;
  part.name = name;
  for (int i = 0; i < 8; ++i)
    part.vertices_m.emplace_back((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
  const std::uint32_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    part.triangles.push_back({f[0], f[1], f[2]});
    part.triangles.push_back({f[0], f[2], f[3]});
  }
  return part;
}

inline geometry::Mesh mesh_of(std::initializer_list<geometry::Part> parts) {
  geometry::Mesh mesh;
  for (const auto& p : parts) mesh.parts.push_back(p);
  return mesh;
}

// A(R1, R2, d): overlap area of two circles of radius R at centre distance d.
inline double circle_overlap_m2(double r, double d) {
  if (d >= 2 * r) return 0.0;
  return 2 * r * r * std::acos(d / (2 * r)) - 0.5 * d * std::sqrt(4 * r * r - d * d);
}

}  // namespace stray::raytrace::test
