// Two-bounce ghost foci (paraxial). A plane-parallel plate of thickness t and index n in a converging
// beam: the ghost reflected at its rear face and again at its front face crosses the plate twice more,
// 2t of glass = 2t/n of reduced path, so it focuses exactly 2t/n in front of the primary image.
// N surfaces give N(N−1)/2 pairs, N more with the detector as a reflector; a ghost off a detector at
// focus and then a window's face at air gap d diverges from a virtual focus 2d (rear face) or
// 2(d + t/n) (front face) before the detector. Mirrors are refused.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "optics/ghost_foci.h"
#include "optics/paraxial.h"

namespace stray::optics {
namespace {

Prescription lens_and_plate(double plate_t, double gap_after) {
  const GlassCatalog& catalog = GlassCatalog::standard();
  Prescription p;
  auto add = [&](double c, double t, const char* material) {
    Surface s;
    s.curvature_per_m = c;
    s.thickness_m = t;
    s.material = material_from_name(material, catalog);
    s.semi_diameter_m = 0.0127;
    p.surfaces.push_back(s);
  };
  add(1 / 0.05, 0.006, "N-BK7");
  add(-1 / 0.08, 0.02, "air");
  add(0.0, plate_t, "FUSED_SILICA");
  add(0.0, gap_after, "air");
  return p;
}

TEST(GhostFoci, PlateGhostFocusesTwoTOverNBeforeTheImage) {
  const double wavelength = 550e-9;
  for (double t : {0.001, 0.003, 0.008}) {
    const Prescription p = lens_and_plate(t, 0.01);
    const double n = p.index_after(2, wavelength);
    const ParaxialResult r = analyse_paraxial(p, wavelength);
    const auto ghosts = two_bounce_ghost_foci(p, wavelength);
    ASSERT_EQ(ghosts.size(), 6u);  // 4 × 3 / 2
    const auto plate = std::find_if(ghosts.begin(), ghosts.end(),
                                    [](const GhostFocus& g) { return g.first_reflection == 3 && g.second_reflection == 2; });
    ASSERT_NE(plate, ghosts.end());
    EXPECT_NEAR(plate->focus_z_m - r.paraxial_image_z_m, -2 * t / n, 1e-15) << t;
    EXPECT_NEAR(plate->focus_from_image_plane_m, plate->focus_z_m - p.image_plane_z_m(), 1e-15);
    // Its blur at the image plane: the marginal ray's slope times the defocus.
    const double u = 1.0 / r.efl_m;  // |u'| of a unit-height collimated ray
    EXPECT_NEAR(plate->image_height_ratio, std::abs(r.paraxial_image_z_m + r.image_plane_defocus_m - plate->focus_z_m) * u, 1e-12);
  }
}

TEST(GhostFoci, CountsPairsAndTheDetector) {
  const double wavelength = 550e-9;
  const Prescription p = lens_and_plate(0.002, 0.01);
  const auto with_detector = two_bounce_ghost_foci(p, wavelength, true);
  EXPECT_EQ(with_detector.size(), 10u);  // 6 + 4
  // With the detector at the paraxial focus, the ghost off the detector and then the plate's rear
  // face (an air gap d in front of it) diverges from the focus's mirror image in that face: a
  // virtual focus 2d before the detector.
  Prescription at_focus = p;
  const ParaxialResult r = analyse_paraxial(p, wavelength);
  at_focus.surfaces.back().thickness_m = r.bfl_m;
  const auto g = two_bounce_ghost_foci(at_focus, wavelength, true);
  const auto det = std::find_if(g.begin(), g.end(), [&](const GhostFocus& x) {
    return x.first_reflection == 4 && x.second_reflection == 3;
  });
  ASSERT_NE(det, g.end());
  EXPECT_NEAR(det->focus_from_image_plane_m, -2 * r.bfl_m, 1e-15);
  // Off the plate's front face instead: the mirror image seen through the plate, 2(d + t/n) before.
  const double n = p.index_after(2, wavelength);
  const auto front = std::find_if(g.begin(), g.end(), [&](const GhostFocus& x) {
    return x.first_reflection == 4 && x.second_reflection == 2;
  });
  EXPECT_NEAR(front->focus_from_image_plane_m, -2 * (r.bfl_m + 0.002 / n), 1e-15);
}

TEST(GhostFoci, MirrorsAreRefused) {
  Prescription p;
  Surface m;
  m.curvature_per_m = -5.0;
  m.thickness_m = -0.1;
  m.material = Material::mirror();
  p.surfaces = {m};
  EXPECT_THROW(two_bounce_ghost_foci(p, 550e-9), InputError);
}

}  // namespace
}  // namespace stray::optics
