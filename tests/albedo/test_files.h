#pragma once
// Helpers for albedo tests: a scratch folder, file I/O, the reference data folder (assets/data).
#include <filesystem>
#include <string>

#include "tests/test_scratch.h"

namespace stray::albedo::testing {

using stray::testing::read_text;
using stray::testing::write_text;
inline std::filesystem::path scratch_dir() { return stray::testing::scratch_dir("albedo"); }

inline std::filesystem::path reference_data(const std::string& relative) {
  return std::filesystem::path(STRAY_SHARED_DATA_DIR) / relative;
}

}  // namespace stray::albedo::testing
