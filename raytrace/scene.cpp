#include "raytrace/scene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "core/error.h"

namespace stray::raytrace {
namespace {

// The device error callback: remember the first error; check_device() turns it into an
// exception after the Embree call returns (throwing through Embree's C frames is not allowed).
struct ErrorSlot {
  std::mutex mutex;
  std::string message;
};

void on_embree_error(void* user, RTCError code, const char* text) {
  auto* slot = static_cast<ErrorSlot*>(user);
  std::lock_guard lock(slot->mutex);
  if (slot->message.empty()) slot->message = fmt::format("Embree error {}: {}", static_cast<int>(code), text ? text : "");
}

// One part's triangles, kept in double for exact normals and distance refinement.
struct PartGeometry {
  std::vector<float> vertices;  // x y z pad per vertex: 16-byte stride, so a 16-byte load of the last vertex is safe
  std::vector<std::uint32_t> indices;
  std::vector<Eigen::Vector3d> v0, normal;  // per triangle: first vertex and unit normal (double)
};

RTCRay to_embree(const Ray& ray) {
  RTCRay r{};
  r.org_x = static_cast<float>(ray.origin_m.x());
  r.org_y = static_cast<float>(ray.origin_m.y());
  r.org_z = static_cast<float>(ray.origin_m.z());
  r.dir_x = static_cast<float>(ray.direction.x());
  r.dir_y = static_cast<float>(ray.direction.y());
  r.dir_z = static_cast<float>(ray.direction.z());
  r.tnear = static_cast<float>(ray.tnear_m);
  r.tfar = std::isinf(ray.tfar_m) ? std::numeric_limits<float>::infinity() : static_cast<float>(ray.tfar_m);
  r.mask = 0xFFFFFFFFu;
  r.flags = 0;
  r.time = 0.0f;
  r.id = 0;
  return r;
}

}  // namespace

struct Scene::Impl {
  ErrorSlot errors;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<PartGeometry> parts;

  void check(const char* what) {
    std::lock_guard lock(errors.mutex);
    if (!errors.message.empty()) throw std::runtime_error(fmt::format("{}: {}", what, errors.message));
  }
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

struct RawRayBatch::Data {
  std::vector<RTCRayHit> rays;
};

RawRayBatch::RawRayBatch(std::span<const Ray> rays) : data_(std::make_unique<Data>()) {
  data_->rays.resize(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    data_->rays[i].ray = to_embree(rays[i]);
    data_->rays[i].hit.geomID = RTC_INVALID_GEOMETRY_ID;
  }
}
RawRayBatch::~RawRayBatch() = default;
RawRayBatch::RawRayBatch(RawRayBatch&&) noexcept = default;
RawRayBatch& RawRayBatch::operator=(RawRayBatch&&) noexcept = default;
std::size_t RawRayBatch::size() const { return data_->rays.size(); }

Scene::Scene(const geometry::Mesh& mesh) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.device = rtcNewDevice(nullptr);
  if (!m.device) throw std::runtime_error(fmt::format("Embree: cannot create device (error {})",
                                                      static_cast<int>(rtcGetDeviceError(nullptr))));
  rtcSetDeviceErrorFunction(m.device, &on_embree_error, &m.errors);  // first, before anything else
  m.scene = rtcNewScene(m.device);
  rtcSetSceneFlags(m.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(m.scene, RTC_BUILD_QUALITY_HIGH);

  lower_m_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  upper_m_ = -lower_m_;
  m.parts.resize(mesh.parts.size());
  std::size_t triangles = 0;
  for (std::size_t pi = 0; pi < mesh.parts.size(); ++pi) {
    const geometry::Part& part = mesh.parts[pi];
    part_names_.push_back(part.name);
    PartGeometry& g = m.parts[pi];
    g.vertices.reserve(4 * part.vertices_m.size());
    for (const auto& v : part.vertices_m) {
      if (!v.allFinite()) throw_input_error("mesh part '{}': non-finite vertex", part.name);
      for (int k = 0; k < 3; ++k) g.vertices.push_back(static_cast<float>(v[k]));
      g.vertices.push_back(0.0f);
      lower_m_ = lower_m_.cwiseMin(v);
      upper_m_ = upper_m_.cwiseMax(v);
      vertices_m_.push_back(v);
    }
    for (const auto& t : part.triangles) {
      for (auto i : t)
        if (i >= part.vertices_m.size())
          throw_input_error("mesh part '{}': vertex index {} out of range ({} vertices)", part.name, i,
                            part.vertices_m.size());
      g.indices.insert(g.indices.end(), t.begin(), t.end());
      const Eigen::Vector3d& a = part.vertices_m[t[0]];
      const Eigen::Vector3d n = (part.vertices_m[t[1]] - a).cross(part.vertices_m[t[2]] - a);
      const double len = n.norm();
      g.v0.push_back(a);
      g.normal.push_back(len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::UnitZ());
    }
    if (part.triangles.empty()) continue;  // nothing to hit; the part keeps its index
    triangles += part.triangles.size();
    RTCGeometry geom = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, g.vertices.data(), 0,
                               4 * sizeof(float), part.vertices_m.size());
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, g.indices.data(), 0,
                               3 * sizeof(std::uint32_t), part.triangles.size());
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(m.scene, geom, static_cast<unsigned>(pi));
    rtcReleaseGeometry(geom);
    m.check(fmt::format("mesh part '{}'", part.name).c_str());
  }
  if (triangles == 0) throw_input_error("mesh has no triangles");
  rtcCommitScene(m.scene);
  m.check("Embree scene commit");
  const double extent = (upper_m_ - lower_m_).norm();
  offset_m_ = std::max(1e-6 * extent, 1e-9);
}

Scene::~Scene() = default;
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;

Hit Scene::intersect(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  rh.ray = to_embree(ray);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context, &rh);
  Hit hit;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
  hit.part = static_cast<int>(rh.hit.geomID);
  hit.primitive = rh.hit.primID;
  const PartGeometry& g = impl_->parts[rh.hit.geomID];
  hit.normal = g.normal[rh.hit.primID];
  // Refine the float distance on the triangle's plane in double precision.
  hit.distance_m = rh.ray.tfar;
  const double denom = hit.normal.dot(ray.direction);
  if (std::abs(denom) > 1e-6) {
    const double t = hit.normal.dot(g.v0[rh.hit.primID] - ray.origin_m) / denom;
    if (std::abs(t - hit.distance_m) <= 1e-3 * std::max(hit.distance_m, offset_m_)) hit.distance_m = t;
  }
  return hit;
}

bool Scene::occluded(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay r = to_embree(ray);
  rtcOccluded1(impl_->scene, &context, &r);
  return r.tfar == -std::numeric_limits<float>::infinity();
}

void Scene::occluded_batch(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const {
  STRAY_CHECK(blocked.size() >= rays.size());
  thread_local std::vector<RTCRay> buffer;
  buffer.resize(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) buffer[i] = to_embree(rays[i]);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcOccluded1M(impl_->scene, &context, buffer.data(), static_cast<unsigned>(buffer.size()), sizeof(RTCRay));
  for (std::size_t i = 0; i < rays.size(); ++i)
    blocked[i] = buffer[i].tfar == -std::numeric_limits<float>::infinity() ? 1 : 0;
}

std::size_t Scene::raw_intersect_all(RawRayBatch& batch) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  std::size_t hits = 0;
  const float tfar_inf = std::numeric_limits<float>::infinity();
  for (RTCRayHit& rh : batch.data_->rays) {
    rh.ray.tfar = tfar_inf;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(impl_->scene, &context, &rh);
    hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  }
  return hits;
}

}  // namespace stray::raytrace
