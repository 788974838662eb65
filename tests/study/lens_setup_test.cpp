// study/lens_setup: a traced lens fitted to its detector mask. A mask whose corner reaches beyond
// the barrel (widest element or exit disk + 1 mm) would put part of the averaging area off the
// detector, where no forward path can land but adjoint paths would start: fit_lens_to_mask places
// the lens again so the barrel and the detector disk reach the corner + the clearance, and leaves a
// lens whose mask already fits unchanged.
#include "study/lens_setup.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

namespace stray::study {
namespace {

const std::string kGauss =
    (std::filesystem::path(STRAY_SOURCE_DIR) / "assets" / "lenses" / "double_gauss_US583336-2.zmx").string();

TEST(LensSetup, FitToMaskWidensTheBarrelAndDetectorToTheMaskCorner) {
  LensSetup lens = load_lens(kGauss, raytrace::TracedLensOptions{}, 0.0063);
  const double before = lens.lens.barrel_radius_m;
  EXPECT_NEAR(before, 0.0089775 + 1e-3, 1e-9);  // the air dummy's DIAM 8.9775 mm is the widest
  const geometry::FocalMask small = geometry::FocalMask::rectangle(0.005, 0.005);
  fit_lens_to_mask(lens, small, 0.0063);
  EXPECT_EQ(lens.lens.barrel_radius_m, before);
  const geometry::FocalMask wide = geometry::FocalMask::rectangle(0.0105, 0.0105);
  fit_lens_to_mask(lens, wide, 0.0063);
  const double corner = std::hypot(0.0105, 0.0105);
  EXPECT_NEAR(lens.lens.barrel_radius_m, corner + 1e-3, 1e-12);
  EXPECT_NEAR(lens.lens.detector().radius_m, lens.lens.barrel_radius_m, 1e-15);
  double barrel_r = 0.0;
  for (const auto& part : lens.lens.mechanics.parts)
    if (part.name == "barrel")
      for (const auto& v : part.vertices_m) barrel_r = std::max(barrel_r, std::hypot(v.x(), v.y()));
  EXPECT_NEAR(barrel_r, lens.lens.barrel_radius_m, 1e-9);
}

}  // namespace
}  // namespace stray::study
