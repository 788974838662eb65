#include "raytrace/escape_sampler.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/units.h"
#include "raytrace/scatter_frame.h"
#include "raytrace/simple_scatter.h"

namespace stray::raytrace {

EntranceCap find_entrance_cap(const Scene& scene) {
  const double top = scene.upper_m().z(), height = top - scene.lower_m().z();
  double bound = 0.0;
  for (const Eigen::Vector3d& v : scene.vertices_m()) bound = std::max(bound, std::hypot(v.x(), v.y()));
  EntranceCap cap;
  cap.z_m = top + 1e-6 * std::max(height, 1e-3);
  constexpr int kRadii = 400, kAzimuths = 16;
  const double step = bound / kRadii;
  // The first run of open radii from the axis out: its outer end is the opening's edge (beyond it
  // the front face of the lip; further out, rays passing outside the baffle do not count).
  double open = -1.0;
  for (int i = 0; i <= kRadii; ++i) {
    const double r = step * i;
    bool any = false;
    for (int a = 0; a < kAzimuths && !any; ++a) {
      const double phi = 2 * kPi * (a + 0.5) / kAzimuths;
      const Hit hit = scene.intersect(Ray{Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), cap.z_m), -Eigen::Vector3d::UnitZ()});
      any = !hit.valid() || hit.distance_m > 0.01 * height;
    }
    if (any) open = r;
    else if (open >= 0) break;
  }
  // A closed top (no opening found): the whole top of the mesh.
  cap.radius_m = open < 0 ? bound : std::min(bound, open + step);
  if (!(cap.radius_m > 0)) cap.radius_m = std::max(bound, 1e-6);
  return cap;
}

EscapeSampler::EscapeSampler(const EntranceCap& cap, double hemisphere_chance)
    : cap_(cap), hemisphere_chance_(hemisphere_chance) {
  STRAY_CHECK(cap.radius_m > 0 && hemisphere_chance > 0 && hemisphere_chance <= 1);
}

double EscapeSampler::cap_pdf(const Eigen::Vector3d& x, const Eigen::Vector3d& s) const {
  const double dz = cap_.z_m - x.z();
  if (!(dz > 0) || !(s.z() > 0)) return 0.0;
  const double t = dz / s.z();
  const Eigen::Vector3d q = x + t * s;
  if (q.x() * q.x() + q.y() * q.y() > cap_.radius_m * cap_.radius_m) return 0.0;
  return t * t / (kPi * cap_.radius_m * cap_.radius_m * s.z());
}

double EscapeSampler::pdf(const Eigen::Vector3d& x, const Eigen::Vector3d& n, const Eigen::Vector3d& s) const {
  // A vertex at or above the cap has no cap branch: the hemisphere takes every sample there.
  const double cap_chance = cap_.z_m > x.z() ? 1.0 - hemisphere_chance_ : 0.0;
  return cap_chance * cap_pdf(x, s) + (1.0 - cap_chance) * std::max(0.0, s.dot(n)) / kPi;
}

EscapeSampler::Sample EscapeSampler::sample(const Eigen::Vector3d& x, const Eigen::Vector3d& n, Rng& rng) const {
  const double cap_chance = cap_.z_m > x.z() ? 1.0 - hemisphere_chance_ : 0.0;
  Sample s;
  if (rng.uniform() < cap_chance) {
    const double r = cap_.radius_m * std::sqrt(rng.uniform()), phi = 2 * kPi * rng.uniform();
    const Eigen::Vector3d q(r * std::cos(phi), r * std::sin(phi), cap_.z_m);
    s.direction = (q - x).normalized();
  } else {
    s.direction = Frame::from_normal(n).to_world(LambertianScatter::cosine_hemisphere(rng.uniform(), rng.uniform())).normalized();
  }
  s.pdf_sr = pdf(x, n, s.direction);
  s.valid = s.pdf_sr > 0 && std::isfinite(s.pdf_sr);
  return s;
}

}  // namespace stray::raytrace
