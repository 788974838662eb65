#pragma once
// The Embree scene of a baffle mesh: closest-hit and occlusion queries in double precision.
// This header (and scene.cpp) is the only place that knows Embree; nothing of embree3/rtcore.h
// leaks out (pimpl).
//
// One Embree geometry per mesh part, so a hit names its part: Hit::part is the index into
// Mesh::parts (Embree geomID == part index). The scene is built with RTC_SCENE_FLAG_ROBUST so a
// ray grazing an edge shared by two triangles (vane tips, tube seams) cannot slip between them,
// and the device's error callback is registered before any other call, so every Embree error
// (at build/commit or later) becomes a std::runtime_error.
//
// Optical surfaces (raytrace/optical_surface.h: a traced lens's refracting surfaces and its
// detector) are Embree user geometries after the mesh parts: part index = mesh part count + k. Their
// intersection is exact and in double precision: the double ray rides along in an extended
// intersect context, so Embree's float ray only orders the candidates. Hit::normal of an optical
// surface is its normal_up() at the hit point; rays leaving one start on it with tnear =
// kOpticalTnearM (see there) rather than with the mesh offset below.
//
// Ray-offset policy (leaving a surface). A ray leaving a surface point p with geometric normal n
// in direction d starts at
//     p' = p + sign(d·n) · offset_m() · n,        offset_m() = 1e-6 · scene extent (≥ 1e-9 m)
// i.e. pushed off the surface along the normal, onto the side the ray leaves by, with tnear = 0.
// Embree stores vertices in float: a hit point computed in double from a float-precision
// distance is off the true plane by ~1e-7 of the scene extent, so 1e-6 clears the surface the
// ray leaves by a factor of ten, while it stays far below any real wall thickness (a 0.1 m
// baffle gets a 0.1 µm offset against vanes ≥ 10 µm thick), so a ray can neither re-hit its own
// triangle nor tunnel through a thin vane. Shadow rays to a target point stop offset_m() short
// of it. Use leave_surface() instead of writing the offset by hand.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/mesh.h"
#include "raytrace/optical_surface.h"

namespace stray::raytrace {

struct Ray {
  Eigen::Vector3d origin_m;
  Eigen::Vector3d direction;  // unit
  double tnear_m = 0.0;
  double tfar_m = std::numeric_limits<double>::infinity();
};

struct Hit {
  double distance_m = std::numeric_limits<double>::infinity();  // along the unit direction
  int part = -1;               // index into Mesh::parts; -1: no hit
  std::uint32_t primitive = 0;  // triangle index within the part
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit geometric normal, (v1−v0)×(v2−v0) orientation
  bool valid() const { return part >= 0; }
};

// Rays in Embree's own layout, made once outside a timed loop (see Scene::raw_intersect_all).
class RawRayBatch {
 public:
  explicit RawRayBatch(std::span<const Ray> rays);
  ~RawRayBatch();
  RawRayBatch(RawRayBatch&&) noexcept;
  RawRayBatch& operator=(RawRayBatch&&) noexcept;
  std::size_t size() const;

 private:
  friend class Scene;
  struct Data;
  std::unique_ptr<Data> data_;
};

class Scene {
 public:
  explicit Scene(const geometry::Mesh& mesh, std::vector<OpticalSurface> optical = {});
  ~Scene();
  Scene(Scene&&) noexcept;
  Scene& operator=(Scene&&) noexcept;
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  // Closest hit along the ray within [tnear, tfar]; Hit::valid() false when nothing is hit.
  Hit intersect(const Ray& ray) const;
  // True when anything lies on the ray within [tnear, tfar].
  bool occluded(const Ray& ray) const;
  // Batched occlusion (rtcOccluded1M): blocked[i] = 1 when rays[i] is occluded, else 0.
  void occluded_batch(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const;

  // Origin for a ray leaving surface point p (normal n) in direction d (ray-offset policy above).
  Eigen::Vector3d leave_surface(const Eigen::Vector3d& p_m, const Eigen::Vector3d& n,
                                const Eigen::Vector3d& d) const {
    return p_m + ((d.dot(n) >= 0.0) ? offset_m_ : -offset_m_) * n;
  }
  double offset_m() const { return offset_m_; }

  std::size_t part_count() const { return part_names_.size(); }
  // The optical surface of `part`, or null for a mesh part.
  const OpticalSurface* optical(int part) const {
    const auto k = static_cast<std::size_t>(part) - mesh_parts_;
    return part >= 0 && static_cast<std::size_t>(part) >= mesh_parts_ && k < optical_.size() ? &optical_[k] : nullptr;
  }
  bool has_optics() const { return !optical_.empty(); }
  std::size_t mesh_part_count() const { return mesh_parts_; }
  const std::string& part_name(int part) const { return part_names_.at(static_cast<std::size_t>(part)); }
  const std::vector<std::string>& part_names() const { return part_names_; }
  // Axis-aligned bounds of every vertex, metres.
  const Eigen::Vector3d& lower_m() const { return lower_m_; }
  const Eigen::Vector3d& upper_m() const { return upper_m_; }
  // Every vertex of the mesh (metres), for source disks that must cover the mesh's projection.
  const std::vector<Eigen::Vector3d>& vertices_m() const { return vertices_m_; }

  // Raw Embree baseline for benchmarks (bench/, `stray bench`): trace every ray of a batch with
  // plain rtcIntersect1 on this scene; the batch is converted to Embree's float layout once, when
  // it is made, so the timed loop is the bare Embree call. Returns the number of rays that hit.
  std::size_t raw_intersect_all(RawRayBatch& batch) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::string> part_names_;
  std::vector<OpticalSurface> optical_;
  std::size_t mesh_parts_ = 0;
  std::vector<Eigen::Vector3d> vertices_m_;
  Eigen::Vector3d lower_m_, upper_m_;
  double offset_m_ = 0.0;
};

}  // namespace stray::raytrace
