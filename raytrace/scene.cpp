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

// The intersect context extended with the double-precision rays (Embree's documented pattern: the
// RTCIntersectContext first, cast back in the callbacks). rays[RTCRay::id] is the double ray of an
// Embree ray; the exact distance of the last accepted optical hit is left in optical_distance.
struct DoubleContext {
  RTCIntersectContext base;
  const Ray* rays = nullptr;  // null (raw benchmark calls): the callbacks use the float ray
  double optical_distance = 0.0;
};

Ray ray_from_float(RTCRayN* ray, unsigned n, unsigned i) {
  Ray r;
  r.origin_m = Eigen::Vector3d(RTCRayN_org_x(ray, n, i), RTCRayN_org_y(ray, n, i), RTCRayN_org_z(ray, n, i));
  r.direction = Eigen::Vector3d(RTCRayN_dir_x(ray, n, i), RTCRayN_dir_y(ray, n, i), RTCRayN_dir_z(ray, n, i)).normalized();
  r.tnear_m = RTCRayN_tnear(ray, n, i);
  r.tfar_m = RTCRayN_tfar(ray, n, i);
  return r;
}

void optical_bounds(const RTCBoundsFunctionArguments* args) {
  const auto* s = static_cast<const OpticalSurface*>(args->geometryUserPtr);
  double z0 = 0.0, z1 = 0.0;
  s->z_range(z0, z1);
  const double r = s->radius_m * (1.0 + 1e-6) + 1e-9;
  RTCBounds* b = args->bounds_o;
  b->lower_x = static_cast<float>(-r), b->lower_y = static_cast<float>(-r), b->lower_z = static_cast<float>(z0);
  b->upper_x = static_cast<float>(r), b->upper_y = static_cast<float>(r), b->upper_z = static_cast<float>(z1);
  // float rounding outwards
  b->lower_x = std::nextafter(b->lower_x, -INFINITY), b->lower_y = std::nextafter(b->lower_y, -INFINITY);
  b->lower_z = std::nextafter(b->lower_z, -INFINITY), b->upper_x = std::nextafter(b->upper_x, INFINITY);
  b->upper_y = std::nextafter(b->upper_y, INFINITY), b->upper_z = std::nextafter(b->upper_z, INFINITY);
}

void optical_intersect(const RTCIntersectFunctionNArguments* args) {
  const auto* s = static_cast<const OpticalSurface*>(args->geometryUserPtr);
  auto* ctx = reinterpret_cast<DoubleContext*>(args->context);
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, args->N);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const Ray r = ctx->rays ? ctx->rays[RTCRayN_id(ray, args->N, i)] : ray_from_float(ray, args->N, i);
    const double tfar = std::min(r.tfar_m, static_cast<double>(RTCRayN_tfar(ray, args->N, i)));
    const auto t = intersect_optical(*s, r.origin_m, r.direction, r.tnear_m, tfar);
    if (!t) continue;
    RTCRayN_tfar(ray, args->N, i) = static_cast<float>(*t);
    // Scene::intersect computes the exact normal of the hit that wins; Ng is not used.
    RTCHitN_Ng_x(hit, args->N, i) = 0.0f;
    RTCHitN_Ng_y(hit, args->N, i) = 0.0f;
    RTCHitN_Ng_z(hit, args->N, i) = 1.0f;
    RTCHitN_u(hit, args->N, i) = 0.0f;
    RTCHitN_v(hit, args->N, i) = 0.0f;
    RTCHitN_primID(hit, args->N, i) = args->primID;
    RTCHitN_geomID(hit, args->N, i) = args->geomID;
    RTCHitN_instID(hit, args->N, i, 0) = RTC_INVALID_GEOMETRY_ID;
    ctx->optical_distance = *t;
  }
}

void optical_occluded(const RTCOccludedFunctionNArguments* args) {
  const auto* s = static_cast<const OpticalSurface*>(args->geometryUserPtr);
  const auto* ctx = reinterpret_cast<const DoubleContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const Ray r = ctx->rays ? ctx->rays[RTCRayN_id(args->ray, args->N, i)] : ray_from_float(args->ray, args->N, i);
    if (intersect_optical(*s, r.origin_m, r.direction, r.tnear_m, r.tfar_m))
      RTCRayN_tfar(args->ray, args->N, i) = -INFINITY;
  }
}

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

Scene::Scene(const geometry::Mesh& mesh, std::vector<OpticalSurface> optical)
    : impl_(std::make_unique<Impl>()), optical_(std::move(optical)), mesh_parts_(mesh.parts.size()) {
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
  if (triangles == 0 && optical_.empty()) throw_input_error("mesh has no triangles");
  for (std::size_t k = 0; k < optical_.size(); ++k) {
    const OpticalSurface& surface = optical_[k];
    part_names_.push_back(surface.name);
    RTCGeometry geom = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geom, 1);
    rtcSetGeometryUserData(geom, const_cast<OpticalSurface*>(&optical_[k]));
    rtcSetGeometryBoundsFunction(geom, &optical_bounds, nullptr);
    rtcSetGeometryIntersectFunction(geom, &optical_intersect);
    rtcSetGeometryOccludedFunction(geom, &optical_occluded);
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(m.scene, geom, static_cast<unsigned>(mesh_parts_ + k));
    rtcReleaseGeometry(geom);
    m.check(fmt::format("optical surface '{}'", surface.name).c_str());
    double z0 = 0, z1 = 0;
    surface.z_range(z0, z1);
    for (double z : {z0, z1})
      for (double sx : {-1.0, 1.0})
        for (double sy : {-1.0, 1.0}) {
          const Eigen::Vector3d v(sx * surface.radius_m, sy * surface.radius_m, z);
          lower_m_ = lower_m_.cwiseMin(v);
          upper_m_ = upper_m_.cwiseMax(v);
          vertices_m_.push_back(v);
        }
  }
  rtcCommitScene(m.scene);
  m.check("Embree scene commit");
  const double extent = (upper_m_ - lower_m_).norm();
  offset_m_ = std::max(1e-6 * extent, 1e-9);
}

Scene::~Scene() = default;
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;

Hit Scene::intersect(const Ray& ray) const {
  DoubleContext context;
  rtcInitIntersectContext(&context.base);
  context.rays = &ray;
  RTCRayHit rh;
  rh.ray = to_embree(ray);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context.base, &rh);
  Hit hit;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
  hit.part = static_cast<int>(rh.hit.geomID);
  hit.primitive = rh.hit.primID;
  if (const OpticalSurface* surface = optical(hit.part)) {
    hit.distance_m = context.optical_distance;
    hit.normal = surface->normal_up(ray.origin_m + hit.distance_m * ray.direction);
    return hit;
  }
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
  DoubleContext context;
  rtcInitIntersectContext(&context.base);
  context.rays = &ray;
  RTCRay r = to_embree(ray);
  rtcOccluded1(impl_->scene, &context.base, &r);
  return r.tfar == -std::numeric_limits<float>::infinity();
}

void Scene::occluded_batch(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const {
  STRAY_CHECK(blocked.size() >= rays.size());
  thread_local std::vector<RTCRay> buffer;
  buffer.resize(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    buffer[i] = to_embree(rays[i]);
    buffer[i].id = static_cast<unsigned>(i);
  }
  DoubleContext context;
  rtcInitIntersectContext(&context.base);
  context.rays = rays.data();
  context.base.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcOccluded1M(impl_->scene, &context.base, buffer.data(), static_cast<unsigned>(buffer.size()), sizeof(RTCRay));
  for (std::size_t i = 0; i < rays.size(); ++i)
    blocked[i] = buffer[i].tfar == -std::numeric_limits<float>::infinity() ? 1 : 0;
}

std::size_t Scene::raw_intersect_all(RawRayBatch& batch) const {
  DoubleContext context;
  rtcInitIntersectContext(&context.base);
  std::size_t hits = 0;
  const float tfar_inf = std::numeric_limits<float>::infinity();
  for (RTCRayHit& rh : batch.data_->rays) {
    rh.ray.tfar = tfar_inf;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(impl_->scene, &context.base, &rh);
    hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  }
  return hits;
}

}  // namespace stray::raytrace
