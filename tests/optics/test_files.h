#pragma once
// Helpers for optics tests: the lens files of tests/data/lenses, a scratch folder, writing text, surfaces.
#include <cmath>
#include <filesystem>
#include <string>
#include <utility>

#include "optics/prescription.h"

#include "tests/test_scratch.h"

namespace stray::optics::testing {

using stray::testing::read_text;
using stray::testing::write_text;
inline std::filesystem::path scratch_dir() { return stray::testing::scratch_dir("optics"); }

inline std::filesystem::path lens_data(const std::string& name) {
  return std::filesystem::path(STRAY_SOURCE_DIR) / "tests" / "data" / "lenses" / name;
}

// A surface of radius R (inf: a plane) with its thickness to the next one, medium and semi-diameter.
inline Surface make_surface(double radius_m, double thickness_m, Material material, double semi_diameter_m) {
  Surface s;
  s.curvature_per_m = std::isinf(radius_m) ? 0.0 : 1.0 / radius_m;
  s.thickness_m = thickness_m;
  s.material = std::move(material);
  s.semi_diameter_m = semi_diameter_m;
  return s;
}

}  // namespace stray::optics::testing
