// Spot-on-mask transmission. Closed forms: a disk of radius r wholly inside a polygon overlaps it
// by πr²; centred on a straight edge by πr²/2; centred on a right-angle corner by πr²/4; a chord
// at distance u gives r²acos(u/r) − u√(r²−u²). The N-slit pieces reproduce FocalMask::nslit
// (same area, same transmits()), and the exact (disk-mixture) and raster (transmits-based)
// integrations agree to the raster's resolution.
#include <cmath>

#include <gtest/gtest.h>

#include "core/random.h"
#include "core/units.h"
#include "sensor/spot_transmission.h"
#include "sensor/starmapper.h"

namespace stray::sensor {
namespace {

using V = Eigen::Vector2d;

TEST(SpotTransmission, DiskPolygonClosedForms) {
  const std::vector<V> square{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  const double r = 0.3;
  EXPECT_NEAR(disk_polygon_overlap_m2({0.1, -0.2}, r, square), kPi * r * r, 1e-14);
  EXPECT_NEAR(disk_polygon_overlap_m2({1.0, 0.2}, r, square), kPi * r * r / 2, 1e-14);
  EXPECT_NEAR(disk_polygon_overlap_m2({1.0, 1.0}, r, square), kPi * r * r / 4, 1e-14);
  const double u = 0.1;  // centre 0.1 outside the edge x = 1
  EXPECT_NEAR(disk_polygon_overlap_m2({1.0 + u, 0.0}, r, square), r * r * std::acos(u / r) - u * std::sqrt(r * r - u * u), 1e-14);
  EXPECT_NEAR(disk_polygon_overlap_m2({3.0, 0.0}, r, square), 0.0, 1e-15);
}

TEST(SpotTransmission, PiecesMatchSharedMask) {
  NSlitDesign d{deg_to_rad(7.0), deg_to_rad(4.0), deg_to_rad(0.2), 0.05};
  const auto mask = d.mask();
  const auto pieces = nslit_pieces(mask);
  double area = 0;
  for (const auto& p : pieces) area += disk_polygon_overlap_m2({0, 0}, 1.0, p);  // r ≫ mask: polygon area
  EXPECT_NEAR(area, mask.area_m2(), 1e-12 * mask.area_m2());
  // Random points: inside a piece ⇔ transmits.
  const auto b = mask.bounds_m();
  Rng rng(3, 4, 5);
  int mismatches = 0;
  for (int i = 0; i < 20000; ++i) {
    const V p{b[0] + (b[2] - b[0]) * rng.uniform(), b[1] + (b[3] - b[1]) * rng.uniform()};
    bool in = false;
    for (const auto& poly : pieces) {
      bool inside_all = true;  // convex, counter-clockwise: left of every edge
      for (std::size_t k = 0; k < poly.size(); ++k) {
        const V e = poly[(k + 1) % poly.size()] - poly[k], q = p - poly[k];
        inside_all &= e.x() * q.y() - e.y() * q.x() >= 0;
      }
      in |= inside_all;
    }
    mismatches += in != mask.transmits(p.x(), p.y());
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(SpotTransmission, ExactAgreesWithRaster) {
  NSlitDesign d{deg_to_rad(6.0), deg_to_rad(3.0), deg_to_rad(0.03), 1.0};
  const auto mask = d.mask();
  for (SpotProfile prof : {SpotProfile::uniform, SpotProfile::gaussian}) {
    const Spot spot{prof, deg_to_rad(0.01)};
    const SpotTransmission exact(mask, spot, SpotIntegration::exact);
    const SpotTransmission raster(mask, spot, SpotIntegration::raster, 200);
    const double o = mask.slit_offset_m(), hw = mask.slit_width_m() / 2;
    for (double dx : {-2.0, -1.0, -0.5, 0.0, 0.4, 1.0}) {
      const double x = -o - hw + dx * spot.radius_m;  // across the first slit's leading edge
      EXPECT_NEAR(exact.fraction(x, 0.01), raster.fraction(x, 0.01), 0.01) << dx;
    }
    // Across the diagonal at its centre.
    for (double dx : {-1.5, -0.3, 0.0, 0.8}) EXPECT_NEAR(exact.fraction(dx * spot.radius_m, 0.0), raster.fraction(dx * spot.radius_m, 0.0), 0.01);
    // Centred in a straight slit: a uniform disk narrower than the slit passes entirely; a
    // Gaussian (σ = r/2) passes erf(hw/(σ√2)) of its light across the slit width.
    const double inside = prof == SpotProfile::uniform ? 1.0 : std::erf(hw / (spot.radius_m / 2) / std::sqrt(2.0));
    EXPECT_NEAR(exact.fraction(-o, 0.0), inside, prof == SpotProfile::uniform ? 1e-12 : 1e-3);
  }
}

TEST(SpotTransmission, EdgeFraction) {
  // Half the light is inside when the centre sits on the edge; the inverse is consistent.
  for (SpotProfile prof : {SpotProfile::uniform, SpotProfile::gaussian}) {
    const Spot s{prof, 2.0};
    EXPECT_NEAR(spot_edge_fraction(s, 0.0), 0.5, 1e-15);
    for (double p : {0.1, 0.3, 0.8}) EXPECT_NEAR(spot_edge_fraction(s, spot_edge_offset_m(s, p)), p, 1e-12);
  }
  // Uniform disk near p = 1/2: s(p) ≈ (π/4)(2p − 1).
  const Spot u{SpotProfile::uniform, 1.0};
  EXPECT_NEAR(spot_edge_offset_m(u, 0.51), kPi / 4 * 0.02, 1e-6);
}

}  // namespace
}  // namespace stray::sensor
