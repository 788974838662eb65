#pragma once
// Star catalogues for the band scan: the Yale Bright Star Catalogue as shipped by the Debian
// package xplanet (/usr/share/xplanet/stars/BSC: '#' comments, then one star a line
// `Dec[deg] RA[h] V "name" BSN HD SAO`) and any CSV whose header names RA, Dec and V columns.
//
// CSV columns (case-insensitive header names): RA as `ra_deg` or `ra` (degrees) or `ra_h` /
// `ra_hours` (hours); Dec as `dec_deg` or `dec` (degrees); V as `v`, `vmag`, `v_mag`, `mag` or
// `magnitude`. Other columns are ignored. Every bad line → InputError "FILE: line N: reason".
#include <filesystem>
#include <istream>
#include <string>
#include <vector>

namespace stray::sensor {

struct Star {
  double ra_rad = 0.0, dec_rad = 0.0, v_mag = 0.0;
  std::string name;
};

inline const char* kXplanetBscPath = "/usr/share/xplanet/stars/BSC";

std::vector<Star> read_xplanet_bsc(const std::filesystem::path& path);
std::vector<Star> read_star_csv(const std::filesystem::path& path);
// Same, from a stream; `name` stands for the file in error messages.
std::vector<Star> read_xplanet_bsc(std::istream& in, const std::filesystem::path& name);
std::vector<Star> read_star_csv(std::istream& in, const std::filesystem::path& name);
// By extension: .csv → CSV, anything else → the xplanet BSC layout.
std::vector<Star> read_star_catalog(const std::filesystem::path& path);

}  // namespace stray::sensor
