// Material rules map part names by `*` patterns, the first match winning; a part that matches
// no rule is an InputError that names the part (docs/cli.md `stray pst --material`).
#include "raytrace/material_map.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace stray::raytrace {
namespace {

TEST(MaterialMap, GlobPatterns) {
  EXPECT_TRUE(pattern_matches("*", "tube"));
  EXPECT_TRUE(pattern_matches("vane_*", "vane_12"));
  EXPECT_FALSE(pattern_matches("vane_*", "tube"));
  EXPECT_TRUE(pattern_matches("*_lip", "entrance_lip"));
  EXPECT_TRUE(pattern_matches("v*e*2", "vane_12"));
  EXPECT_FALSE(pattern_matches("vane", "vane_1"));
  EXPECT_TRUE(pattern_matches("vane_1", "vane_1"));
}

TEST(MaterialMap, FirstMatchWinsAndUnmatchedPartIsNamed) {
  const std::vector<MaterialRule> rules = {parse_material_rule("vane_*=abg:0.001,0.01,2", "--material"),
                                           parse_material_rule("tube=lambertian:0.04", "--material"),
                                           parse_material_rule("*=absorber", "--material")};
  const auto models = assign_materials(rules, {"tube", "vane_1", "entrance_lip"});
  ASSERT_EQ(models.size(), 3u);
  EXPECT_EQ(models[0].description(), "lambertian:0.04");
  EXPECT_NE(models[1].description().find("abg"), std::string::npos);
  EXPECT_TRUE(models[2].is_absorber());
  try {
    assign_materials({rules[0]}, {"vane_1", "tube"});
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'tube'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_material_rule("noequals", "--material"), InputError);
  EXPECT_THROW(parse_material_rule("=absorber", "--material"), InputError);
}

}  // namespace
}  // namespace stray::raytrace
