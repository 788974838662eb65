// The cleanliness limit and the focal breakdown of the report (study/focal_budget.h,
// docs/model.md §5.4), on the default scenario with fewer paths:
//  - the breakdown's mechanisms and lens-scatter terms each go through the same convolution as
//    the total, so they sum to the worst case's focal irradiance (to 1 %: the PST table
//    interpolates log-linearly between its samples, which is not additive);
//  - the level found by reusing the traced light agrees with tracing again: the default
//    scenario re-run with cl at 0.8 × and 1.25 × that level (its own paths, same seed) detects
//    the design star everywhere below it and misses it somewhere above it (the cl share grows
//    by 10^(0.926·Δlog10² L): ×0.4 and ×2.5 here, far beyond the paths' noise);
//  - the same through a traced lens with scatter on its surfaces (star_tracker_lens.toml), every
//    surface's cl term moved together;
//  - without a cl term nothing is computed and the reason says so.
#include "study/focal_budget.h"

#include <cmath>
#include <filesystem>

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

// The same through the traced Double Gauss of star_tracker_lens.toml, its surface scatter
// roughness:1 on all ten surfaces and cl on the eight that face air: the limit bisects over every
// surface's cl term at once and agrees with tracing again at 0.8 × and 1.25 × (the default's cl
// terms set to that level on every surface).
ChainResult run_lens_with(const std::string& surface_scatter) {
  Scenario s = Scenario::load(std::filesystem::path(STRAY_SOURCE_DIR) / "assets/scenarios/star_tracker_lens.toml");
  s.set("pst.rays", "100000");
  s.set("pst.angles_deg", "\"0:90:2\"");
  s.set("optics.surface_scatter", "\"" + surface_scatter + "\"");
  const RunSetup setup = setup_run(s, false, 1);
  return run_chain(setup, [](int, int, const std::string&) {});
}

TEST(FocalBudget, TracedLensCleanlinessLimitAgreesWithTracingAgain) {
  const ChainResult r = run_lens_with("roughness:1+cl:300");
  const CleanlinessLimit& c = r.cleanliness;
  ASSERT_TRUE(c.computed) << c.reason;
  ASSERT_TRUE(c.failing_level.has_value()) << "detected up to level 1000";
  EXPECT_GT(*c.failing_level, 300.0);
  EXPECT_TRUE(r.detected_everywhere);
  EXPECT_EQ(c.levels_now, std::vector<double>{300.0});
  const double lo = 0.8 * *c.failing_level, hi = 1.25 * *c.failing_level;
  EXPECT_TRUE(run_lens_with(fmt::format("roughness:1+cl:{}", lo)).detected_everywhere) << lo;
  EXPECT_FALSE(run_lens_with(fmt::format("roughness:1+cl:{}", std::min(hi, 1000.0))).detected_everywhere) << hi;
  const FocalBreakdown& b = r.worst_focal;
  ASSERT_TRUE(b.available);
  ASSERT_EQ(b.by_term.size(), 2u);
  EXPECT_EQ(b.by_term[0].term, "roughness:1");
  EXPECT_EQ(b.by_term[0].surfaces, 10);
  EXPECT_EQ(b.by_term[1].surfaces, 8);  // not in the two cemented interfaces
  double parts = 0;
  for (const auto& [name, v] : b.lens_terms_w_m2) parts += v;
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
