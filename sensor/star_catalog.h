#pragma once
// Star catalogues for the band scan: the Yale Bright Star Catalogue as shipped by the Debian
// package xplanet (/usr/share/xplanet/stars/BSC: '#' comments, then one star a line
// `Dec[deg] RA[h] V "name" BSN HD SAO`) and any CSV whose header names RA, Dec and V columns.
//
// Size limit (issue 18): at most max_stars() stars (default kDefaultMaxStars, `stray --max-stars
// N`); the reader stops at the first star past it with an InputError naming the line and the
// limit. A star costs ~56 bytes (more with a name over 15 characters): 1e7 stars ~0.6 GB, twice
// that while the vector grows. Real catalogues: the BSC 9 110 stars, Hipparcos 1.2e5, Tycho-2
// 2.5e6. A line longer than kMaxCatalogLine characters is refused (bounded memory per line).
//
// CSV columns (case-insensitive header names): RA as `ra_deg` or `ra` (degrees) or `ra_h` /
// `ra_hours` (hours); Dec as `dec_deg` or `dec` (degrees); V as `v`, `vmag`, `v_mag`, `mag` or
// `magnitude`. Other columns are ignored. Every bad line → InputError "FILE: line N: reason".
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <istream>
#include <string>
#include <vector>

namespace stray::sensor {

struct Star {
  double ra_rad = 0.0, dec_rad = 0.0, v_mag = 0.0;
  std::string name;
};

inline constexpr std::uint64_t kDefaultMaxStars = 10'000'000;
inline constexpr std::size_t kMaxCatalogLine = 65536;
std::uint64_t max_stars();
void set_max_stars(std::uint64_t n);  // n >= 1

inline const char* kXplanetBscPath = "/usr/share/xplanet/stars/BSC";

std::vector<Star> read_xplanet_bsc(const std::filesystem::path& path);
std::vector<Star> read_star_csv(const std::filesystem::path& path);
// Same, from a stream; `name` stands for the file in error messages.
std::vector<Star> read_xplanet_bsc(std::istream& in, const std::filesystem::path& name);
std::vector<Star> read_star_csv(std::istream& in, const std::filesystem::path& name);
// By extension: .csv → CSV, anything else → the xplanet BSC layout.
std::vector<Star> read_star_catalog(const std::filesystem::path& path);

}  // namespace stray::sensor
