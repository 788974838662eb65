// Star catalogue readers: a fixture in the xplanet BSC layout and a CSV, written by the test;
// every malformed line is refused with the file name and line number; the real BSC of the Debian
// package xplanet (when installed) holds 9096 stars, Sirius (V = −1.46) the brightest.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/units.h"
#include "sensor/star_catalog.h"

namespace stray::sensor {
namespace {

std::filesystem::path write_fixture(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("stray_catalog_test_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p;
}

std::string error_of(const std::filesystem::path& p) {
  try {
    read_star_catalog(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(StarCatalog, XplanetLayout) {
  const auto p = write_fixture("bsc", "# comment\n\n#    Dec      RA   Mag  Name\n"
                                      "-16.7161  6.7525 -1.46 \"  9Alp CMa\" 2491  48915 151881\n"
                                      " 89.2641  2.5303  2.02 \"  1Alp UMi\"  424   8890    308\n"
                                      "  0.0     0.0     4.00\n");
  const auto stars = read_star_catalog(p);
  ASSERT_EQ(stars.size(), 3u);
  EXPECT_NEAR(rad_to_deg(stars[0].dec_rad), -16.7161, 1e-12);
  EXPECT_NEAR(rad_to_deg(stars[0].ra_rad), 6.7525 * 15, 1e-12);
  EXPECT_DOUBLE_EQ(stars[0].v_mag, -1.46);
  EXPECT_EQ(stars[1].name, "1Alp UMi");
  std::filesystem::remove(p);
}

TEST(StarCatalog, BadLinesNameFileAndLine) {
  const auto p1 = write_fixture("bad1", "# c\n 10.0 1.0 3.0 \"a\"\n 10.0 abc 3.0 \"b\"\n");
  EXPECT_NE(error_of(p1).find(p1.string() + ": line 3"), std::string::npos) << error_of(p1);
  const auto p2 = write_fixture("bad2", " 95.0 1.0 3.0\n");
  EXPECT_NE(error_of(p2).find("line 1"), std::string::npos);
  const auto p3 = write_fixture("bad3", " 5.0 25.0 3.0\n");
  EXPECT_NE(error_of(p3).find("right ascension"), std::string::npos);
  const auto p4 = write_fixture("bad4", " 5.0 2.0\n");
  EXPECT_NE(error_of(p4).find("line 1"), std::string::npos);
  EXPECT_THROW(read_star_catalog("/nonexistent/catalog"), InputError);
  for (const auto& p : {p1, p2, p3, p4}) std::filesystem::remove(p);
}

TEST(StarCatalog, Csv) {
  const auto p = write_fixture("stars.csv", "name,RA_h,Dec,Vmag,extra\nSirius,6.7525,-16.7161,-1.46,x\n\"Pole, star\",2.5303,89.2641,2.02,y\n");
  const auto stars = read_star_catalog(p);
  ASSERT_EQ(stars.size(), 2u);
  EXPECT_NEAR(rad_to_deg(stars[0].ra_rad), 6.7525 * 15, 1e-12);
  EXPECT_EQ(stars[1].name, "Pole, star");
  const auto q = write_fixture("deg.csv", "ra_deg,dec_deg,v\n101.2875,-16.7161,-1.46\n10,20\n");
  EXPECT_NE(error_of(q).find(q.string() + ": line 3"), std::string::npos) << error_of(q);
  const auto r = write_fixture("nocols.csv", "a,b,c\n1,2,3\n");
  EXPECT_NE(error_of(r).find("header"), std::string::npos);
  for (const auto& f : {p, q, r}) std::filesystem::remove(f);
}

TEST(StarCatalog, RealXplanetBsc) {
  if (!std::filesystem::exists(kXplanetBscPath)) GTEST_SKIP() << "xplanet not installed";
  const auto stars = read_star_catalog(kXplanetBscPath);
  EXPECT_EQ(stars.size(), 9096u);
  double vmin = 99;
  for (const auto& s : stars) vmin = std::min(vmin, s.v_mag);
  EXPECT_DOUBLE_EQ(vmin, -1.46);
}

}  // namespace
}  // namespace stray::sensor
