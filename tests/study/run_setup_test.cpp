// The scenario → objects step of `stray run`. Expected: the shipped default scenario file
// assets/scenarios/starmapper.toml holds exactly the built-in defaults (so `stray run` without an
// argument and `stray run assets/scenarios/starmapper.toml` are the same run); the default maps
// to the docs/model.md §4 design case (D = 56 mm → aperture radius 28 mm, N-slit with B = 0.54 deg²,
// whose transmitting area is ≈ B·f², since each slit's area is f·w times its length), the §2
// reference albedo grid (H 500..800 km step 100 → 4 altitudes, φ 22.5..35° step 2.5 → 6
// elevations); the shipped star tracker is valid; errors found after loading name the key and
// the file line where it was given.
#include "study/run_setup.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/units.h"

namespace stray::study {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kAssets = fs::path(STRAY_SOURCE_DIR) / "assets" / "scenarios";

TEST(RunSetup, ShippedDefaultScenarioEqualsBuiltInDefaults) {
  const Scenario file = Scenario::load(kAssets / "starmapper.toml");
  EXPECT_EQ(file.to_json(), Scenario::defaults().to_json());
  // Every section of the schema is present in the file (the file documents them all).
  std::ifstream in(kAssets / "starmapper.toml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const auto& spec : scenario_schema()) {
    // Appended piecewise: `"[" + std::string` trips GCC 12's false -Wrestrict (PR 105329).
    std::string section = "[";
    section += spec.path.substr(0, spec.path.rfind('.'));
    section += "]";
    EXPECT_THAT(text, HasSubstr(section)) << spec.path;
  }
}

TEST(RunSetup, DefaultIsTheDesignAndReferenceCase) {
  const RunSetup s = setup_run(Scenario::defaults(), false, 7);
  EXPECT_TRUE(s.design.has_value());
  EXPECT_DOUBLE_EQ(s.aperture_radius_m, 0.028);
  EXPECT_DOUBLE_EQ(s.pmt.aperture_m, 0.056);
  EXPECT_EQ(s.altitudes_km.size(), 4u);
  EXPECT_EQ(s.elevations_deg.size(), 6u);
  EXPECT_DOUBLE_EQ(s.elevations_deg.back(), 35.0);
  EXPECT_EQ(s.pst_options.seed, 7u);
  EXPECT_DOUBLE_EQ(s.exclusion_angle_deg, 25.0);
  const double b_sr = 0.54 * kDegToRad * kDegToRad;
  EXPECT_NEAR(s.focal_mask.area_m2(), b_sr * s.focal_length_m * s.focal_length_m, 0.02 * b_sr * 0.01);
  EXPECT_NEAR(s.pmt.slit_solid_angle_sr, b_sr, 1e-6 * b_sr);
  EXPECT_EQ(s.orbit.samples, 96);
  // Spectrum bins no wider than the PST sampling.
  EXPECT_LE(s.integration.theta_bin_rad, deg_to_rad(s.angles_deg[1] - s.angles_deg[0]) + 1e-12);
}

TEST(RunSetup, QuickShrinksTheWork) {
  const RunSetup s = setup_run(Scenario::defaults(), true, 1);
  EXPECT_LE(s.pst_options.paths_per_angle, 3000u);
  EXPECT_LE(s.orbit.samples, 8);
  EXPECT_GE(s.angles_deg[1] - s.angles_deg[0], 2.0 - 1e-12);
  EXPECT_DOUBLE_EQ(s.angles_deg.back(), 90.0);
}

TEST(RunSetup, StarTrackerIsAnArray) {
  const RunSetup s = setup_run(Scenario::load(kAssets / "star_tracker.toml"), true, 1);
  EXPECT_EQ(s.detector, "array");
  EXPECT_DOUBLE_EQ(s.array.aperture_m, 0.030);
  EXPECT_EQ(s.focal_mask.kind(), geometry::FocalMask::Kind::rectangle);
}

std::string setup_error(const std::string& toml) {
  const fs::path dir = fs::temp_directory_path() / ("stray_run_setup_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / "s.toml";
  std::ofstream(p) << toml;
  try {
    setup_run(Scenario::load(p), true, 1);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(RunSetup, ErrorsNameKeyAndLine) {
  EXPECT_THAT(setup_error("[materials]\nassign = [\"vane*=absorber\"]\n"), HasSubstr("s.toml:2: key 'materials.assign'"));
  EXPECT_THAT(setup_error("[baffle.set]\nlength_mm = -3\n"), HasSubstr("key 'baffle.set'"));
  EXPECT_THAT(setup_error("[baffle.set]\nnot_a_key = 3\n"), HasSubstr("not_a_key"));
  EXPECT_THAT(setup_error("[pst]\nangles_deg = \"0:90:x\"\n"), HasSubstr("s.toml:2: key 'pst.angles_deg'"));
  EXPECT_THAT(setup_error("[detector.pmt]\nwrong_key = 1\n"), HasSubstr("detector.pmt.wrong_key"));
  EXPECT_THAT(setup_error("[optics]\naperture_radius_mm = 20\n"), HasSubstr("s.toml:2: key 'optics.aperture_radius_mm'"));
  EXPECT_THAT(setup_error("[earth]\nreflectance = \"file\"\n"), HasSubstr("earth.grid_file"));
  EXPECT_THAT(setup_error("[albedo]\nbin_deg = 3\n"), HasSubstr("albedo.bin_deg"));
}

}  // namespace
}  // namespace stray::study
