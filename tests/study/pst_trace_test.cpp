// The shared PST set-up: the directions of an angle × azimuth grid are θ-outer, ψ-inner, in
// radians, and label_points gives each traced point back exactly the degree values it was traced
// for (30° survives the round trip through radians bit for bit, not as 29.999999999999996°).
#include <gtest/gtest.h>

#include <vector>

#include "core/units.h"
#include "study/pst_trace.h"

namespace stray::study {
namespace {

TEST(PstTrace, DirectionsAreThetaOuterPsiInner) {
  const auto dirs = source_directions({10, 30}, {0, 90, 180});
  ASSERT_EQ(dirs.size(), 6u);
  EXPECT_DOUBLE_EQ(dirs[0].theta_rad, deg_to_rad(10));
  EXPECT_DOUBLE_EQ(dirs[2].psi_rad, deg_to_rad(180));
  EXPECT_DOUBLE_EQ(dirs[3].theta_rad, deg_to_rad(30));
  EXPECT_DOUBLE_EQ(dirs[4].psi_rad, deg_to_rad(90));
}

TEST(PstTrace, LabelPointsRestoresTheGivenDegrees) {
  const std::vector<double> angles{0.1, 30, 47.5}, azimuths{0, 33.3};
  raytrace::PstCurve curve;
  curve.points.resize(angles.size() * azimuths.size());
  label_points(curve, angles, azimuths);
  for (std::size_t i = 0; i < curve.points.size(); ++i) {
    EXPECT_EQ(curve.points[i].theta_deg, angles[i / 2]);
    EXPECT_EQ(curve.points[i].psi_deg, azimuths[i % 2]);
  }
}

}  // namespace
}  // namespace stray::study
