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

ExitDirect::ExitDirect(const Scene& scene, double exit_radius_m, const EntranceCap& cap, double side_chance,
                       double whole_disk_chance)
    : scene_(scene), exit_radius_m_(exit_radius_m), cap_(cap), side_chance_(side_chance),
      whole_disk_chance_(whole_disk_chance) {
  STRAY_CHECK(exit_radius_m > 0 && cap.radius_m > 0 && whole_disk_chance > 0 && whole_disk_chance <= 1 &&
              side_chance > 0 && side_chance <= 1);
}

double ExitDirect::sample(const Eigen::Vector3d& s, Rng& rng) const {
  if (!(s.z() > 0)) return 0.0;  // from behind the exit plane: no direct light
  const double r1 = exit_radius_m_, r2 = cap_.radius_m;
  const double exit_area = kPi * r1 * r1;
  const Eigen::Vector2d c = -cap_.z_m / s.z() * Eigen::Vector2d(s.x(), s.y());
  const double d = c.norm();
  const double lens_area = disk_overlap_area_m2(r1, r2, d);
  const double lens_chance = lens_area > 0 ? 1.0 - whole_disk_chance_ : 0.0;
  auto in_lens = [&](const Eigen::Vector2d& y) { return y.squaredNorm() <= r1 * r1 && (y - c).squaredNorm() <= r2 * r2; };
  Eigen::Vector2d y;
  if (rng.uniform() < lens_chance) {
    // Rejection from the lens's bounding box: along u = c/d from max(−r1, d − r2) to
    // min(r1, d + r2); across, the chord's half-length when the chord lies between the centres,
    // else the smaller radius. Acceptance is above 0.6 in every case.
    const Eigen::Vector2d u = d > 0 ? Eigen::Vector2d(c / d) : Eigen::Vector2d::UnitX();
    const Eigen::Vector2d v(-u.y(), u.x());
    const double u0 = std::max(-r1, d - r2), u1 = std::min(r1, d + r2);
    double half = std::min(r1, r2);
    if (d > std::abs(r1 - r2)) {
      const double a = (d * d + r1 * r1 - r2 * r2) / (2 * d);
      if (a >= 0 && a <= d) half = std::sqrt(std::max(0.0, r1 * r1 - a * a));
    }
    bool found = false;
    for (int attempt = 0; attempt < 1000 && !found; ++attempt) {
      y = (u0 + (u1 - u0) * rng.uniform()) * u + half * (2 * rng.uniform() - 1) * v;
      found = in_lens(y);
    }
    if (!found) return 0.0;  // (probability below 0.4^1000)
  } else {
    const double r = r1 * std::sqrt(rng.uniform()), phi = 2 * kPi * rng.uniform();
    y = Eigen::Vector2d(r * std::cos(phi), r * std::sin(phi));
  }
  const double pdf = lens_chance * (in_lens(y) ? 1.0 / lens_area : 0.0) + (1.0 - lens_chance) / exit_area;
  // A ray that misses the cap can only leave through a side opening: traced with probability
  // side_chance (weight 1/side_chance), as the adjoint's shadow rays.
  const Eigen::Vector3d origin(y.x(), y.y(), 0.0);
  const double weight = side_roulette_weight(cap_, origin, s, side_chance_, rng);
  if (weight == 0 || scene_.occluded(Ray{origin, s})) return 0.0;
  return weight * s.z() / (exit_area * pdf);
}

}  // namespace stray::raytrace
