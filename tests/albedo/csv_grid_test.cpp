// Headerless CSV lat/lon grids: rows south→north, columns west→east, any size; the CERES
// files (180 × 360 at 1°, 18 × 36 at 10°) read as fractions; the two resolutions of the same year
// have the same area-weighted global mean (the 10° map is the block average of the 1° map, so the
// means agree to rounding of the file values); malformed files are refused with file, line, column.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>

#include "albedo/csv_grid.h"
#include "core/error.h"
#include "core/units.h"
#include "test_files.h"

namespace stray::albedo {
namespace {
using namespace stray::albedo::testing;

TEST(CsvGrid, ReadsTheCeresFiles) {
  const auto fine = reference_data("ceres/ceres2018_all_sky_1x1.csv");
  const auto coarse = reference_data("ceres/ceres2018_all_sky_10x10.csv");
  ASSERT_TRUE(std::filesystem::exists(fine) && std::filesystem::exists(coarse)) << "reference CERES data missing from assets/data";
  const ReflectanceGrid a = read_csv_grid(fine.string(), GridUnits::fraction);
  const ReflectanceGrid b = read_csv_grid(coarse.string(), GridUnits::fraction);
  EXPECT_EQ(a.rows(), 180u);
  EXPECT_EQ(a.columns(), 360u);
  EXPECT_EQ(b.rows(), 18u);
  EXPECT_EQ(b.columns(), 36u);
  for (double v : a.values()) ASSERT_TRUE(v > 0.1 && v < 0.75) << v;
  EXPECT_NEAR(a.area_weighted_mean(), b.area_weighted_mean(), 0.01);
  EXPECT_GT(a.area_weighted_mean(), 0.2);
  EXPECT_LT(a.area_weighted_mean(), 0.4);
  // Lookup: the cell centre (−89.5°, −179.5°) is the first value of the file.
  EXPECT_DOUBLE_EQ(a.at(deg_to_rad(-89.5), deg_to_rad(-179.5)), a.value(0, 0));
  EXPECT_DOUBLE_EQ(a.at(deg_to_rad(89.9), deg_to_rad(179.9)), a.value(179, 359));
  // Polar rows are brighter than the tropics in the all-sky albedo.
  EXPECT_GT(b.value(0, 0), b.value(9, 0));
}

TEST(CsvGrid, PercentUnitsAndLookupOrientation) {
  const auto dir = scratch_dir();
  write_text(dir / "g.csv", "10,20,30,40\n50,60,70,80\n");
  const ReflectanceGrid g = read_csv_grid((dir / "g.csv").string(), GridUnits::percent);
  EXPECT_EQ(g.rows(), 2u);
  EXPECT_EQ(g.columns(), 4u);
  EXPECT_NEAR(g.at(deg_to_rad(-45), deg_to_rad(-135)), 0.10, 1e-15);  // south-west cell
  EXPECT_NEAR(g.at(deg_to_rad(45), deg_to_rad(135)), 0.80, 1e-15);    // north-east cell
  EXPECT_NEAR(g.at(deg_to_rad(45), deg_to_rad(-135 + 360)), 0.50, 1e-15);  // 225° E wraps to 135° W
  EXPECT_NEAR(g.at_direction(1, 1, 1), 0.70, 1e-15);  // 35.3° N, 45° E
  std::filesystem::remove_all(dir);
}

TEST(CsvGrid, MalformedFilesAreRefusedWithFileAndLine) {
  struct Case {
    const char* text;
    int line;
    const char* reason;
    GridUnits units = GridUnits::fraction;
  };
  const std::vector<Case> cases = {
      {"0.1,0.2\n0.3,nan\n", 2, "not a finite number"},
      {"0.1,0.2\n0.3\n", 2, "1 values, but the first row has 2"},
      {"0.1,0.2\n0.3,abc\n", 2, "not a number"},
      {"0.1,0.2\n0.3,\n", 2, "not a number"},
      {"0.1,-0.2\n0.3,0.4\n", 1, "negative"},
      {"0.1,0.2\n0.3,30\n", 2, "exceeds"},
      {"0.1,0.2\n\n0.3,0.4\n", 2, "blank line"},
      {"10,20\n30,151\n", 2, "exceeds", GridUnits::percent},
      {"0.1,inf\n", 1, "finite"},
  };
  const auto dir = scratch_dir();
  for (const Case& c : cases) {
    const auto path = dir / "bad.csv";
    write_text(path, c.text);
    try {
      read_csv_grid(path.string(), c.units);
      ADD_FAILURE() << c.text << " accepted";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path.string() + ": line " + std::to_string(c.line) + ":"), std::string::npos) << msg;
      EXPECT_NE(msg.find(c.reason), std::string::npos) << msg;
    }
  }
  std::filesystem::remove_all(dir);
}

// Missing-cell rule: zonal mean of the row's valid cells; an empty row copies its nearest row.
TEST(ReflectanceGrid, MissingCellsFilledByZonalMeanThenNearestRow) {
  const std::vector<double> v = {0.2, 0.0, 0.4, 0.0,   // row 0: two valid → 0.3
                                 0.0, 0.0, 0.0, 0.0,   // row 1: empty → copies row 0 (row 2 is farther? no: equidistant)
                                 0.1, 0.5, 0.1, 0.5,   // row 2: full
                                 0.0, 0.0, 0.0, 0.0};  // row 3: empty → copies row 2
  std::vector<bool> m = {false, true, false, true, true, true, true, true,
                         false, false, false, false, true, true, true, true};
  const ReflectanceGrid g(4, 4, v, m, "t");
  EXPECT_EQ(g.missing_cells(), 10u);
  EXPECT_DOUBLE_EQ(g.value(0, 1), 0.3);
  EXPECT_DOUBLE_EQ(g.value(1, 0), (0.2 + 0.1) / 2);  // equidistant rows 0 and 2: mean
  EXPECT_DOUBLE_EQ(g.value(1, 1), (0.3 + 0.5) / 2);
  EXPECT_DOUBLE_EQ(g.value(3, 1), 0.5);
}

}  // namespace
}  // namespace stray::albedo
