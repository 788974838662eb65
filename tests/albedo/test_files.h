#pragma once
// Helpers for albedo tests: a scratch folder, file I/O, the shared data folder.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace stray::albedo::testing {

inline std::filesystem::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::temp_directory_path() /
             (std::string("stray_albedo_") + info->test_suite_name() + "_" + info->name() + "_" +
              std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

inline std::filesystem::path reference_data(const std::string& relative) {
  return std::filesystem::path(STRAY_SHARED_DATA_DIR) / relative;
}

}  // namespace stray::albedo::testing
