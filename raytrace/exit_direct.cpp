#include "raytrace/exit_direct.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/units.h"

namespace stray::raytrace {

double disk_overlap_area_m2(double r1, double r2, double d) {
  if (d >= r1 + r2) return 0.0;
  const double small = std::min(r1, r2);
  if (d <= std::abs(r1 - r2)) return kPi * small * small;
  const double a1 = std::acos(std::clamp((d * d + r1 * r1 - r2 * r2) / (2 * d * r1), -1.0, 1.0));
  const double a2 = std::acos(std::clamp((d * d + r2 * r2 - r1 * r1) / (2 * d * r2), -1.0, 1.0));
  const double k = (-d + r1 + r2) * (d + r1 - r2) * (d - r1 + r2) * (d + r1 + r2);
  return r1 * r1 * a1 + r2 * r2 * a2 - 0.5 * std::sqrt(std::max(0.0, k));
}

ExitDirect::ExitDirect(const Scene& scene, double exit_radius_m, const SkyPredictor& sky, double whole_disk_chance)
    : scene_(scene), exit_radius_m_(exit_radius_m), sky_(sky), whole_disk_chance_(whole_disk_chance) {
  STRAY_CHECK(exit_radius_m > 0 && sky_.cap().radius_m > 0 && whole_disk_chance > 0 && whole_disk_chance <= 1);
}

ExitDirect::Direction ExitDirect::prepare(const Eigen::Vector3d& s) const {
  Direction p;
  p.s = s;
  if (!(s.z() > 0)) return p;  // from behind the exit plane: no direct light
  const double r1 = exit_radius_m_, r2 = sky_.cap().radius_m;
  p.centre = -sky_.cap().z_m / s.z() * Eigen::Vector2d(s.x(), s.y());
  const double d = p.centre.norm();
  p.lens_area_m2 = disk_overlap_area_m2(r1, r2, d);
  p.lens_chance = p.lens_area_m2 > 0 ? 1.0 - whole_disk_chance_ : 0.0;
  // The lens's bounding box: along u = c/d from max(−r1, d − r2) to min(r1, d + r2); across, the
  // chord's half-length when the chord lies between the centres, else the smaller radius.
  // Rejection from it accepts above 0.6 of the draws in every case.
  p.u = d > 0 ? Eigen::Vector2d(p.centre / d) : Eigen::Vector2d::UnitX();
  p.v = Eigen::Vector2d(-p.u.y(), p.u.x());
  p.u0 = std::max(-r1, d - r2);
  p.u1 = std::min(r1, d + r2);
  p.half = std::min(r1, r2);
  if (d > std::abs(r1 - r2)) {
    const double a = (d * d + r1 * r1 - r2 * r2) / (2 * d);
    if (a >= 0 && a <= d) p.half = std::sqrt(std::max(0.0, r1 * r1 - a * a));
  }
  return p;
}

double ExitDirect::sample(const Direction& p, double miss_weight, Rng& rng) const {
  const Eigen::Vector3d& s = p.s;
  if (!(s.z() > 0)) return 0.0;
  const double r1 = exit_radius_m_, r2 = sky_.cap().radius_m;
  const double exit_area = kPi * r1 * r1;
  auto in_lens = [&](const Eigen::Vector2d& y) { return y.squaredNorm() <= r1 * r1 && (y - p.centre).squaredNorm() <= r2 * r2; };
  // No lens: every ray from the disk misses the cap (it can leave only through a side opening),
  // so the sample's side roulette decides before anything is drawn.
  if (p.lens_chance == 0 && miss_weight == 0) return 0.0;
  Eigen::Vector2d y;
  if (rng.uniform() < p.lens_chance) {
    bool found = false;
    for (int attempt = 0; attempt < 1000 && !found; ++attempt) {
      y = (p.u0 + (p.u1 - p.u0) * rng.uniform()) * p.u + p.half * (2 * rng.uniform() - 1) * p.v;
      found = in_lens(y);
    }
    if (!found) return 0.0;  // (probability below 0.4^1000)
  } else {
    const double r = r1 * std::sqrt(rng.uniform()), phi = 2 * kPi * rng.uniform();
    y = Eigen::Vector2d(r * std::cos(phi), r * std::sin(phi));
  }
  const double pdf = p.lens_chance * (in_lens(y) ? 1.0 / p.lens_area_m2 : 0.0) + (1.0 - p.lens_chance) / exit_area;
  // A ray predicted blocked (it misses the cap or crosses an opaque ring): the roulette's weight,
  // as for the adjoint's shadow rays.
  const Eigen::Vector3d origin(y.x(), y.y(), 0.0);
  const double side_weight = sky_.shadow_weight(origin, s, miss_weight);
  if (side_weight == 0 || scene_.occluded(Ray{origin, s})) return 0.0;
  return side_weight * s.z() / (exit_area * pdf);
}

}  // namespace stray::raytrace
