// The cleanliness limit and the focal breakdown of the report (study/focal_budget.h,
// docs/model.md §5.4), on the default scenario with fewer paths:
//  - the breakdown's mechanisms and lens-scatter terms each go through the same convolution as
//    the total, so they sum to the worst case's focal irradiance (to 1 %: the PST table
//    interpolates log-linearly between its samples, which is not additive);
//  - the level found by reusing the traced light agrees with tracing again: the default
//    scenario re-run with cl at 0.8 × and 1.25 × that level (its own paths, same seed) detects
//    the design star everywhere below it and misses it somewhere above it (the cl share grows
//    by 10^(0.926·Δlog10² L): ×0.4 and ×2.5 here, far beyond the paths' noise);
//  - through a traced, AR-coated singlet with scatter on both surfaces the limit takes both
//    surfaces' cl terms, and the breakdown lists and sums the surfaces' terms;
//  - without a cl term nothing is computed and the reason says so.
#include "study/focal_budget.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "study/chain.h"
#include "study/scenario.h"

namespace stray::study {
namespace {

ChainResult run_with(const std::string& lens_scatter) {
  Scenario s = Scenario::defaults();
  s.set("pst.rays", "40000");
  s.set("pst.angles_deg", "\"0:90:2\"");
  s.set("optics.lens_scatter", "\"" + lens_scatter + "\"");
  const RunSetup setup = setup_run(s, false, 1);
  return run_chain(setup, [](int, int, const std::string&) {});
}

TEST(FocalBudget, CleanlinessLimitAgreesWithTracingAgain) {
  const ChainResult r = run_with("roughness:1,6+cl:300");
  const CleanlinessLimit& c = r.cleanliness;
  ASSERT_TRUE(c.computed) << c.reason;
  ASSERT_TRUE(c.failing_level.has_value()) << "detected up to level 1000";
  EXPECT_FALSE(c.fails_at_every_level);
  EXPECT_GT(*c.failing_level, 300.0);  // detected at the scenario's own level (the run says so)
  EXPECT_TRUE(r.detected_everywhere);
  EXPECT_LT(*c.failing_level, 1000.0);
  EXPECT_FALSE(c.where.empty());
  const double lo = 0.8 * *c.failing_level, hi = 1.25 * *c.failing_level;
  EXPECT_TRUE(run_with(fmt::format("roughness:1,6+cl:{}", lo)).detected_everywhere) << lo;
  EXPECT_FALSE(run_with(fmt::format("roughness:1,6+cl:{}", std::min(hi, 1000.0))).detected_everywhere) << hi;

  const FocalBreakdown& b = r.worst_focal;
  ASSERT_TRUE(b.available);
  double mech = 0, terms = 0;
  for (double v : b.by_mechanism_w_m2) mech += v;
  for (const auto& [name, v] : b.lens_terms_w_m2) terms += v;
  EXPECT_NEAR(mech, b.total_w_m2, 1e-2 * b.total_w_m2);
  EXPECT_GT(b.by_mechanism_w_m2[2], 0.0);  // optics scatter
  EXPECT_NEAR(terms, b.by_mechanism_w_m2[2], 1e-2 * b.total_w_m2);  // every optics scatter is a lens term here
  ASSERT_EQ(b.lens_terms_w_m2.size(), 2u);
  EXPECT_EQ(b.lens_terms_w_m2[1].first, "cl:300");
}

// A traced lens: the default starmapper behind a plano-convex N-BK7 singlet (f ≈ 100 mm, its
// 28 mm exit aperture), AR-coated to R = 0 with a black detector, roughness:1 and cl:300 on both
// surfaces. The limit is computed over both surfaces' cl terms (one level, 300); the breakdown
// lists each surface's terms and sums them by term, a share of the optics scatter. (Whether the
// bisection's level agrees with tracing again is the lumped test's above: the same code, and a
// traced verdict here is decided by the barrel's noisy sunlight.)
ChainResult run_lens_with(const std::string& surface_scatter) {
  const std::filesystem::path lens = std::filesystem::temp_directory_path() / "stray_focal_budget_singlet.toml";
  std::ofstream(lens) << "[[surface]]\nradius_mm = 51.68\nthickness_mm = 12\nmaterial = \"N-BK7\"\n"
                         "semi_diameter_mm = 29\ncoating = \"ar:0\"\n[[surface]]\nthickness_mm = 92\n"
                         "material = \"air\"\nsemi_diameter_mm = 29\ncoating = \"ar:0\"\n";
  Scenario s = Scenario::defaults();
  s.set("pst.rays", "40000");
  s.set("pst.angles_deg", "\"0:90:2\"");
  s.set("optics.model", "\"lens\"");
  s.set("optics.lens_file", "\"" + lens.string() + "\"");
  s.set("optics.detector_reflectance", "0.0");
  s.set("optics.surface_scatter", "\"" + surface_scatter + "\"");
  const RunSetup setup = setup_run(s, false, 1);
  return run_chain(setup, [](int, int, const std::string&) {});
}

TEST(FocalBudget, TracedLensLimitAndBreakdownTakeEverySurfacesTerms) {
  const ChainResult r = run_lens_with("roughness:1+cl:300");
  const CleanlinessLimit& c = r.cleanliness;
  ASSERT_TRUE(c.computed) << c.reason;
  EXPECT_EQ(c.levels_now, std::vector<double>{300.0});
  EXPECT_GT(c.evaluations, 0);
  const FocalBreakdown& b = r.worst_focal;
  ASSERT_TRUE(b.available);
  ASSERT_EQ(b.lens_terms_w_m2.size(), 4u);
  EXPECT_EQ(b.lens_terms_w_m2[0].first, "lens_s1:roughness:1");
  EXPECT_EQ(b.lens_terms_w_m2[3].first, "lens_s2:cl:300");
  ASSERT_EQ(b.by_term.size(), 2u);
  EXPECT_EQ(b.by_term[0].term, "roughness:1");
  EXPECT_EQ(b.by_term[0].surfaces, 2);
  EXPECT_EQ(b.by_term[1].surfaces, 2);
  double parts = 0;
  for (const auto& [name, v] : b.lens_terms_w_m2) parts += v;
  EXPECT_GT(parts, 0.0);
  EXPECT_NEAR(parts, b.by_term[0].w_m2 + b.by_term[1].w_m2, 1e-12 * parts);
  EXPECT_LE(parts, b.by_mechanism_w_m2[2] * 1.01);  // a share of the optics scatter (the rest: lens edges and mounts)
}

TEST(FocalBudget, NoParticleTermNoLimit) {
  const ChainResult r = run_with("roughness:1,6");
  EXPECT_FALSE(r.cleanliness.computed);
  EXPECT_NE(r.cleanliness.reason.find("cl:LEVEL"), std::string::npos) << r.cleanliness.reason;
}

}  // namespace
}  // namespace stray::study
