// Surface sag z(r) = c r²/(1 + √(1 − (1+k) c² r²)): a sphere (k = 0) is R − √(R² − r²), a paraboloid
// (k = −1) is exactly c r²/2, the slope is dz/dr = c r/√(1 − (1+k) c² r²) plus the asphere's terms;
// beyond the conic's domain the sag is NaN. The index after a surface is the glass's, after a mirror
// the medium before it; the light runs towards −z after an odd number of mirrors.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "optics/prescription.h"

namespace stray::optics {
namespace {

TEST(Surface, SphereSagIsTheCircle) {
  for (double radius : {0.05, -0.02, 1.3}) {
    Surface s;
    s.curvature_per_m = 1.0 / radius;
    for (double r : {0.0, 0.001, 0.004, 0.0125, 0.0199}) {
      const double expected = radius - std::copysign(std::sqrt(radius * radius - r * r), radius);
      EXPECT_NEAR(s.sag_m(r), expected, 1e-15 * std::abs(radius)) << radius << " " << r;
    }
  }
  Surface plane;
  EXPECT_EQ(plane.sag_m(0.3), 0.0);
}

TEST(Surface, ParaboloidSagIsCR2Over2) {
  Surface s;
  s.curvature_per_m = 1.0 / 0.1;
  s.conic = -1.0;
  for (double r : {0.0, 0.01, 0.05, 0.2, 1.0}) EXPECT_NEAR(s.sag_m(r), s.curvature_per_m * r * r / 2.0, 1e-15) << r;
}

TEST(Surface, SlopeIsTheDerivativeAndTheDomainEnds) {
  Surface s;
  s.curvature_per_m = 1.0 / 0.03;
  s.conic = 0.7;  // oblate ellipsoid
  s.aspheric = {0.0, 2.5e3, -4e5};  // r⁴ and r⁶ terms
  for (double r : {0.001, 0.008, 0.015}) {
    const double h = 1e-7;
    EXPECT_NEAR(s.sag_slope(r), (s.sag_m(r + h) - s.sag_m(r - h)) / (2 * h), 1e-7) << r;
  }
  Surface conic_only = s;
  conic_only.aspheric.clear();
  EXPECT_NEAR(s.sag_m(0.01) - conic_only.sag_m(0.01), 2.5e3 * 1e-8 - 4e5 * 1e-12, 1e-18);
  // 1 − (1 + k) c² r² < 0 beyond r = R/√(1 + k).
  EXPECT_TRUE(std::isnan(s.sag_m(0.03 / std::sqrt(1.7) * 1.001)));
  EXPECT_TRUE(std::isnan(s.sag_slope(0.03 / std::sqrt(1.7) * 1.001)));
  // The paraxial curvature includes the r² term of an asphere: z ≈ (c/2 + a_0) r².
  Surface a;
  a.curvature_per_m = 10.0;
  a.aspheric = {1.5};
  EXPECT_DOUBLE_EQ(a.paraxial_curvature_per_m(), 13.0);
}

TEST(Prescription, IndicesDirectionsAndStop) {
  const GlassCatalog& catalog = GlassCatalog::standard();
  Prescription p;
  p.surfaces.resize(4);
  p.surfaces[0].material = material_from_name("N-BK7", catalog);
  p.surfaces[0].thickness_m = 0.004;
  p.surfaces[1].thickness_m = 0.05;
  p.surfaces[2].material = material_from_name("mirror", catalog);
  p.surfaces[2].thickness_m = -0.03;
  p.surfaces[3].thickness_m = -0.01;
  p.surfaces[1].is_stop = true;
  const double n = catalog.index("N-BK7", 550e-9);
  EXPECT_DOUBLE_EQ(p.index_before(0, 550e-9), 1.0);
  EXPECT_DOUBLE_EQ(p.index_after(0, 550e-9), n);
  EXPECT_DOUBLE_EQ(p.index_before(1, 550e-9), n);
  EXPECT_DOUBLE_EQ(p.index_after(1, 550e-9), 1.0);
  EXPECT_DOUBLE_EQ(p.index_after(2, 550e-9), 1.0);
  EXPECT_EQ(p.direction_after(1), 1);
  EXPECT_EQ(p.direction_after(2), -1);
  EXPECT_EQ(p.stop_index(), 1u);
  EXPECT_NEAR(p.vertex_z_m(3), 0.024, 1e-15);
  EXPECT_NEAR(p.image_plane_z_m(), 0.014, 1e-15);
  EXPECT_TRUE(p.has_mirror());
  EXPECT_NO_THROW(p.validate());
  p.surfaces[3].is_stop = true;
  EXPECT_THROW(p.validate(), InputError);
}

TEST(Material, NamesResolve) {
  const GlassCatalog& catalog = GlassCatalog::standard();
  EXPECT_EQ(material_from_name("AIR", catalog).kind, MaterialKind::air);
  EXPECT_EQ(material_from_name("Mirror", catalog).kind, MaterialKind::mirror);
  const Material m = material_from_name("model:1.5168,64.17", catalog);
  EXPECT_EQ(m.kind, MaterialKind::glass);
  EXPECT_EQ(m.glass.dispersion, Dispersion::model);
  EXPECT_EQ(m.glass.index(kLineD_m), 1.5168);
  EXPECT_EQ(m.name(), "model:1.5168,64.17");
  EXPECT_THROW(material_from_name("model:1.5", catalog), InputError);
  EXPECT_THROW(material_from_name("model:1.5,x", catalog), InputError);
  EXPECT_THROW(material_from_name("unobtainium", catalog), InputError);
}

}  // namespace
}  // namespace stray::optics
