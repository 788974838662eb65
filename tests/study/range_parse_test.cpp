// Ranges start:stop:step are inclusive of stop when it falls on the grid (docs/cli.md); the values are
// start + i·step exactly (no accumulated drift), and malformed text is an InputError naming the flag.
#include "study/range_parse.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace stray::study {
namespace {

TEST(RangeParse, InclusiveGrid) {
  const auto v = parse_range("0:90:0.5", "--angles");
  ASSERT_EQ(v.size(), 181u);
  EXPECT_EQ(v.front(), 0.0);
  EXPECT_EQ(v.back(), 90.0);
  EXPECT_DOUBLE_EQ(v[3], 1.5);
  const auto w = parse_range("0:1:0.1", "--angles");
  ASSERT_EQ(w.size(), 11u);
  EXPECT_EQ(w.back(), 1.0);
}

TEST(RangeParse, StopOffGridAndSingleValue) {
  const auto v = parse_range("10:25:10", "--angles");
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[1], 20.0);
  EXPECT_EQ(parse_range("7.5", "--angles"), std::vector<double>{7.5});
  EXPECT_EQ(parse_range("5:5:1", "--angles"), std::vector<double>{5.0});
}

TEST(RangeParse, BadInputNamesTheFlag) {
  for (const char* bad : {"", "a:b:c", "0:10", "0:10:0", "0:10:-1", "10:0:1", "0:nan:1", "0:inf:1", "1:2:3:4", "0:1e9:1e-9"}) {
    try {
      parse_range(bad, "--angles");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--angles"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace stray::study
