#pragma once
// Helpers for optics tests: the lens files of tests/data/lenses, a scratch folder, writing text.
#include <filesystem>
#include <string>

#include "tests/test_scratch.h"

namespace stray::optics::testing {

using stray::testing::read_text;
using stray::testing::write_text;
inline std::filesystem::path scratch_dir() { return stray::testing::scratch_dir("optics"); }

inline std::filesystem::path lens_data(const std::string& name) {
  return std::filesystem::path(STRAY_SOURCE_DIR) / "tests" / "data" / "lenses" / name;
}

}  // namespace stray::optics::testing
