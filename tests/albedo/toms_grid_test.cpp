// TOMS level-3 text grids (docs/model.md §3): the reader accepts exactly the layout of the shared files
// (3 header lines, rows south→north, 288 fixed-width 3-digit percent values 25 per line, a
// "lat = x" trailer per row, 999 = missing), converts percent to fraction, fills and counts the
// missing cells, refuses every malformed variant with file + line, and the writer reproduces the
// files byte for byte.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "albedo/synthetic_grid.h"
#include "albedo/toms_grid.h"
#include "core/error.h"
#include "core/units.h"
#include "test_files.h"

namespace stray::albedo {
namespace {
using namespace stray::albedo::testing;

// Independent count of the 999 fields: every 3-character field of the value lines.
std::size_t count_fill_fields(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::size_t n = 0;
  for (int i = 0; std::getline(in, line); ++i) {
    if (i < 3) continue;
    const auto lat = line.find("lat");
    const std::string data = line.substr(1, lat == std::string::npos ? std::string::npos : lat - 1);
    for (std::size_t k = 0; k + 3 <= data.size(); k += 3)
      if (data.compare(k, 3, "999") == 0) ++n;
  }
  return n;
}

TEST(TomsGrid, ReadsTheAnnualMeanFile) {
  const auto path = reference_data("toms/toms2005_annual_mean_L3.txt");
  ASSERT_TRUE(std::filesystem::exists(path)) << "reference data missing: " << path;
  std::string title;
  const ReflectanceGrid g = read_toms_grid(path.string(), &title);
  EXPECT_EQ(g.rows(), 180u);
  EXPECT_EQ(g.columns(), 288u);
  EXPECT_EQ(g.missing_cells(), 0u);
  EXPECT_NE(title.find("2005"), std::string::npos);
  // First value of the file (89.5°S, 179.375°W) is 107 %; polar values exceed 100 %.
  EXPECT_DOUBLE_EQ(g.value(0, 0), 1.07);
  EXPECT_DOUBLE_EQ(g.at(deg_to_rad(-89.5), deg_to_rad(-179.375)), 1.07);
  const auto [lo, hi] = std::minmax_element(g.values().begin(), g.values().end());
  EXPECT_GE(*lo, 0.0);
  EXPECT_GT(*hi, 1.0);
  EXPECT_LE(*hi, kMaxReflectance);
  EXPECT_NEAR(g.cell_centre_lon_deg(0), -179.375, 1e-12);
  EXPECT_NEAR(g.cell_centre_lat_deg(179), 89.5, 1e-12);
}

// The daily file has 999 gaps (polar night, orbit gaps): they are counted, and each filled cell of
// a row with data gets that row's zonal mean of the valid cells.
TEST(TomsGrid, DailyFileGapsAreCountedAndFilled) {
  const auto path = reference_data("toms/toms_2005-01-01_daily_L3.txt");
  ASSERT_TRUE(std::filesystem::exists(path)) << "reference data missing: " << path;
  const ReflectanceGrid g = read_toms_grid(path.string());
  const std::size_t fills = count_fill_fields(read_text(path));
  EXPECT_GT(fills, 0u);
  EXPECT_EQ(g.missing_cells(), fills);
  std::size_t checked_rows = 0;
  for (std::size_t r = 0; r < g.rows(); ++r) {
    double sum = 0;
    std::size_t valid = 0, missing = 0;
    for (std::size_t c = 0; c < g.columns(); ++c) {
      if (g.was_missing(r, c)) ++missing;
      else sum += g.value(r, c), ++valid;
    }
    for (std::size_t c = 0; c < g.columns(); ++c) EXPECT_LE(g.value(r, c), kMaxReflectance);
    if (missing == 0 || valid == 0) continue;
    ++checked_rows;
    for (std::size_t c = 0; c < g.columns(); ++c)
      if (g.was_missing(r, c)) {
        EXPECT_NEAR(g.value(r, c), sum / valid, 1e-12);
      }
  }
  EXPECT_GT(checked_rows, 0u);
  EXPECT_EQ(g.clamped_negative_cells(), 4u);  // the four −1 % cells of the file
}

TEST(TomsGrid, WriterReproducesTheSharedFilesByteForByte) {
  for (const char* name : {"toms/toms2005_annual_mean_L3.txt", "toms/toms_2005-01-01_daily_L3.txt"}) {
    const auto path = reference_data(name);
    ASSERT_TRUE(std::filesystem::exists(path)) << "reference data missing: " << path;
    std::string title;
    const ReflectanceGrid g = read_toms_grid(path.string(), &title);
    std::ostringstream out;
    write_toms_grid(out, g, title);
    // Negative noise values (−1 %) are read as 0 and so written back as 0: the only differences.
    std::string original;
    std::size_t replaced = 0;
    {
      std::istringstream in(read_text(path));
      int i = 0;
      for (std::string line; std::getline(in, line); ++i) {
        const std::size_t end = std::min(line.find("lat"), line.size());
        for (std::size_t k = 1; i >= 3 && k + 3 <= end; k += 3)
          if (line.compare(k, 3, " -1") == 0) line.replace(k, 3, "  0"), ++replaced;
        original += line + "\n";
      }
    }
    EXPECT_EQ(replaced, g.clamped_negative_cells());
    EXPECT_EQ(out.str(), original) << name;
  }
}

// Writer → reader on a grid of our own: values survive to the 1 % quantisation of the format,
// and cells marked missing come back as missing.
TEST(TomsGrid, RoundTripOfASyntheticGrid) {
  std::vector<double> v(180 * 288);
  std::vector<bool> missing(v.size(), false);
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = 0.01 * static_cast<double>((k * 37) % 151);
  for (std::size_t k = 100; k < 400; ++k) missing[k] = true;
  const ReflectanceGrid g(180, 288, v, missing, "test");
  const auto dir = scratch_dir();
  std::ostringstream out;
  write_toms_grid(out, g, "round trip");
  write_text(dir / "g.txt", out.str());
  const ReflectanceGrid back = read_toms_grid((dir / "g.txt").string());
  EXPECT_EQ(back.missing_cells(), 300u);
  for (std::size_t r = 0; r < 180; ++r)
    for (std::size_t c = 0; c < 288; ++c)
      if (!g.was_missing(r, c)) {
        ASSERT_NEAR(back.value(r, c), g.value(r, c), 1e-12);
      }
  const ReflectanceGrid s = synthetic_grid();
  std::ostringstream out2;
  write_toms_grid(out2, s, "synthetic");
  write_text(dir / "s.txt", out2.str());
  const ReflectanceGrid sb = read_toms_grid((dir / "s.txt").string());
  for (std::size_t k = 0; k < s.values().size(); ++k) ASSERT_NEAR(sb.values()[k], s.values()[k], 0.005);
  std::filesystem::remove_all(dir);
}

// Every malformed variant of a valid file is refused, naming the file and the offending line.
TEST(TomsGrid, MalformedFilesAreRefusedWithFileAndLine) {
  std::ostringstream out;
  write_toms_grid(out, synthetic_grid(), "valid");
  std::vector<std::string> lines;
  {
    std::istringstream in(out.str());
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  ASSERT_EQ(lines.size(), 3u + 180u * 12u);
  auto join = [](const std::vector<std::string>& ls) {
    std::string s;
    for (const auto& l : ls) s += l + "\n";
    return s;
  };
  struct Case {
    const char* what;
    std::vector<std::string> lines;
    int line;             // expected line in the message
    const char* reason;   // expected words in the message
  };
  std::vector<Case> cases;
  auto edit = [&](const char* what, int line_no, const char* reason, auto f) {
    auto ls = lines;
    f(ls);
    cases.push_back({what, ls, line_no, reason});
  };
  edit("missing last row", 2152, "ends early", [](auto& ls) { ls.resize(ls.size() - 12); });
  edit("extra row", 2164, "after the last row", [&](auto& ls) { ls.push_back(lines[3]); });
  edit("short row", 15, "short row", [](auto& ls) { ls[14] = ls[14].substr(0, 1 + 3 * 12) + "   lat =  -89.5"; });
  edit("short line", 4, "short line", [](auto& ls) { ls[3] = ls[3].substr(0, 40); });
  edit("non-digit", 5, "not a 3-digit integer", [](auto& ls) { ls[4][7] = 'x'; });
  edit("missing trailer", 27, "missing row trailer", [](auto& ls) { ls[26] = ls[26].substr(0, 1 + 3 * 13); });
  edit("wrong trailer", 27, "expected -88.5", [](auto& ls) { ls[26].replace(ls[26].size() - 5, 5, "-87.5"); });
  edit("negative", 6, "negative", [](auto& ls) { ls[5].replace(1, 3, "-10"); });
  edit("negative noise is clamped, not a large one", 6, "noise floor", [](auto& ls) { ls[5].replace(1, 3, " -6"); });
  edit("above 150 %", 7, "exceeds", [](auto& ls) { ls[6].replace(1, 3, "151"); });
  edit("bad longitude header", 2, "Longitudes", [](auto& ls) { ls[1] = " Longitudes:  288 bins"; });
  edit("header not tiling", 3, "do not tile", [](auto& ls) {
    ls[2] = " Latitudes :  170 bins centered on  89.5   S to  89.5   N  (1.00 degree steps)  ";
  });
  edit("blank field", 8, "blank", [](auto& ls) { ls[7].replace(4, 3, "   "); });
  const auto dir = scratch_dir();
  for (const Case& c : cases) {
    const auto path = dir / "bad.txt";
    write_text(path, join(c.lines));
    try {
      read_toms_grid(path.string());
      ADD_FAILURE() << c.what << ": accepted";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path.string()), std::string::npos) << c.what << ": " << msg;
      EXPECT_NE(msg.find("line " + std::to_string(c.line) + ":"), std::string::npos) << c.what << ": " << msg;
      EXPECT_NE(msg.find(c.reason), std::string::npos) << c.what << ": " << msg;
    }
  }
  EXPECT_THROW(read_toms_grid((dir / "none.txt").string()), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace stray::albedo
