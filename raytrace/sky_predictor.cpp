#include "raytrace/sky_predictor.h"

#include <algorithm>
#include <cmath>

#include "core/units.h"

namespace stray::raytrace {

SkyPredictor SkyPredictor::scan(const Scene& scene, const EntranceCap& cap) {
  SkyPredictor p;
  p.cap_ = cap;
  const double top = scene.upper_m().z(), height = std::max(top - scene.lower_m().z(), 1e-6);
  double bound = 0.0;
  for (const Eigen::Vector3d& v : scene.vertices_m()) bound = std::max(bound, std::hypot(v.x(), v.y()));
  const double tol = 1e-7 * height, skip = 1e-5 * height;
  p.tolerance_m_ = 1e-6 * height;
  constexpr int kRadii = 400, kAzimuths = 16, kMaxCrossings = 64;
  const double step = bound / kRadii;
  const double start_z = top + 1e-3 * height;

  struct Run {
    double z;
    int first, last;  // radius indices
  };
  std::vector<Run> open, done;
  std::vector<double> crossings[kAzimuths];
  for (int i = 1; i <= kRadii; ++i) {
    const double r = step * i;
    for (int a = 0; a < kAzimuths; ++a) {
      const double phi = 2 * kPi * (a + 0.5) / kAzimuths;
      const Eigen::Vector3d origin(r * std::cos(phi), r * std::sin(phi), start_z);
      crossings[a].clear();
      double tnear = 0.0;
      for (int k = 0; k < kMaxCrossings; ++k) {
        Ray ray{origin, -Eigen::Vector3d::UnitZ()};
        ray.tnear_m = tnear;
        const Hit hit = scene.intersect(ray);
        if (!hit.valid()) break;
        crossings[a].push_back(start_z - hit.distance_m);
        // Past this surface by more than the float rounding of the distance, so that the next
        // query does not meet the same face again.
        tnear = hit.distance_m + skip;
      }
    }
    // Levels crossed at this radius by every azimuth's ray.
    std::vector<double> levels;
    for (double z : crossings[0]) {
      bool everywhere = true;
      for (int a = 1; a < kAzimuths && everywhere; ++a)
        everywhere = std::any_of(crossings[a].begin(), crossings[a].end(), [&](double w) { return std::abs(w - z) <= tol; });
      if (everywhere) levels.push_back(z);
    }
    // Extend the runs open at the previous radius, start new ones, close the rest.
    std::vector<Run> next;
    for (double z : levels) {
      auto it = std::find_if(open.begin(), open.end(), [&](const Run& run) { return std::abs(run.z - z) <= tol; });
      if (it != open.end()) {
        next.push_back({it->z, it->first, i});
        open.erase(it);
      } else {
        next.push_back({z, i, i});
      }
    }
    done.insert(done.end(), open.begin(), open.end());
    open = std::move(next);
  }
  done.insert(done.end(), open.begin(), open.end());
  for (const Run& run : done) {
    if (run.last == run.first) continue;  // a single radius: no trusted extent
    p.rings_.push_back({run.z, step * (run.first + 0.5), step * (run.last - 0.5)});
  }
  std::sort(p.rings_.begin(), p.rings_.end(), [](const OpaqueRing& a, const OpaqueRing& b) { return a.z_m > b.z_m; });
  return p;
}

}  // namespace stray::raytrace
