#pragma once
// Helpers for geometry tests: a fresh scratch folder per test and small file writers.
#include <filesystem>
#include <string>

#include "tests/test_scratch.h"

namespace stray::geometry::testing {

using stray::testing::read_text;
using stray::testing::write_text;
inline std::filesystem::path scratch_dir() { return stray::testing::scratch_dir("geometry"); }

}  // namespace stray::geometry::testing
