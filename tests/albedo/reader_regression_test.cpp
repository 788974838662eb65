// Regression tests for the inputs the libFuzzer targets found (tests/fuzz, issue 9), each also in
// the seed corpus. A reader must refuse a bad file with stray::InputError naming the file and line
// — never another exception (std::stoi/std::stod threw std::out_of_range / std::invalid_argument,
// which main() reports as an internal error) and never allocate what a header merely announces.
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "albedo/grid_limits.h"
#include "albedo/toms_grid.h"
#include "core/error.h"

namespace stray::albedo {
namespace {

std::string refusal(const std::string& text) {
  std::istringstream in(text);
  try {
    (void)read_toms_grid(in, "f.txt");
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(TomsReaderRegression, BinCountBeyondIntIsAnInputError) {
  const std::string e = refusal(
      " t\n Longitudes:  99999999999 bins centered on 179.375 W to 179.375 E  (1.25 degree steps)\n");
  EXPECT_NE(e.find("f.txt: line 2"), std::string::npos) << e;
  EXPECT_NE(e.find("exceed"), std::string::npos) << e;
}

TEST(TomsReaderRegression, DotAsANumberIsAnInputError) {
  const std::string e = refusal(" t\n Longitudes:  4 bins centered on . W to 135 E  (90 degree steps)\n");
  EXPECT_NE(e.find("f.txt: line 2: '.' is not a number"), std::string::npos) << e;
}

TEST(TomsReaderRegression, HugeAnnouncedGridOverAShortFileFailsWithoutAllocating) {
  // 36000 × 18000 cells (5 GB of doubles) announced, no data. With the default cell limit (1e8,
  // albedo/grid_limits.h) the header is refused at line 3, naming --max-grid-cells; with the limit
  // raised, "file ends early" at line 4, still without allocating the announced size.
  const std::string header =
      " t\n Longitudes:  36000 bins centered on 179.995 W to 179.995 E  (0.01 degree steps)\n"
      " Latitudes :  18000 bins centered on 89.995 S to 89.995 N  (0.01 degree steps)\n";
  const std::string e = refusal(header);
  EXPECT_NE(e.find("f.txt: line 3: the header announces 36000 × 18000 = 648000000 cells"), std::string::npos) << e;
  EXPECT_NE(e.find("--max-grid-cells"), std::string::npos) << e;
  set_max_grid_cells(1'000'000'000);
  const std::string raised = refusal(header);
  set_max_grid_cells(kDefaultMaxGridCells);
  EXPECT_NE(raised.find("f.txt: line 4: file ends early"), std::string::npos) << raised;
}

TEST(TomsReaderRegression, OverlongTrailerNumberIsAnInputError) {
  std::string text =
      " t\n Longitudes:    4 bins centered on 135.000 W to 135.000 E  (90.00 degree steps)  \n"
      " Latitudes :    2 bins centered on  45.0   S to  45.0   N  (90.00 degree steps)  \n";
  text += "  30 30 30 30   lat = -" + std::string(400, '4') + "\n  30 30 30 30   lat =   45.0\n";
  const std::string e = refusal(text);
  EXPECT_NE(e.find("f.txt: line 4"), std::string::npos) << e;
}

}  // namespace
}  // namespace stray::albedo
