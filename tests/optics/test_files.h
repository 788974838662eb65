#pragma once
// Helpers for optics tests: the lens files of tests/data/lenses, a scratch folder, writing text.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace stray::optics::testing {

inline std::filesystem::path lens_data(const std::string& name) {
  return std::filesystem::path(STRAY_SOURCE_DIR) / "tests" / "data" / "lenses" / name;
}

inline std::filesystem::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::temp_directory_path() /
             (std::string("stray_optics_") + info->test_suite_name() + "_" + info->name() + "_" +
              std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

}  // namespace stray::optics::testing
