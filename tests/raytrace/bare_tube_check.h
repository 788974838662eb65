#pragma once
// The closed-form check of the exit-side direct part (docs/model.md §1.10), shared by the plain
// and the binned adjoint's tests: on a bare absorbing tube of radius R and length L (exit radius
// R) every point of the curve over `dirs` is cos θ·A(R, R, L tan θ)/(πR²) within 3σ and, where
// that is not 0, within 1 %, with no scattered light.
#include <cmath>
#include <cstdio>
#include <span>

#include <gtest/gtest.h>

#include "core/units.h"
#include "raytrace/pst_problem.h"
#include "raytrace/test_meshes.h"

namespace stray::raytrace::test {

inline void expect_bare_tube_direct_closed_form(const PstCurve& curve, std::span<const SourceDirection> dirs, double r_m,
                                                double l_m, const char* label) {
  ASSERT_EQ(curve.points.size(), dirs.size());
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const double t = dirs[i].theta_rad;
    const double exact = std::cos(t) * circle_overlap_m2(r_m, l_m * std::tan(t)) / (kPi * r_m * r_m);
    const PstPoint& p = curve.points[i];
    EXPECT_EQ(p.scattered.mean, 0.0);
    EXPECT_NEAR(p.pst.mean, exact, 3 * p.pst.std_error + 1e-15) << p.theta_deg;
    if (exact > 0) {
      EXPECT_LT(p.pst.rel_error(), 0.01) << p.theta_deg;
    }
    std::printf("θ=%4.1f %s direct %.5e ± %.1e   closed form %.5e\n", p.theta_deg, label, p.pst.mean, p.pst.std_error,
                exact);
  }
}

}  // namespace stray::raytrace::test
