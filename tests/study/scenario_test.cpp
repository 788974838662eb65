// Scenario files are strict. Expected: the generated reference (`--print-defaults`) is itself a
// valid scenario that loads to exactly the defaults; an unknown key, a wrong type, a value out of
// range or a bad choice is refused with the file, the line and the key named; paths resolve
// against the scenario file's folder; --set overrides are checked like the file.
#include "study/scenario.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"

namespace stray::study {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path write_temp(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("stray_scenario_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p;
}

std::string load_error(const std::string& text) {
  const fs::path p = write_temp("bad.toml", text);
  try {
    Scenario::load(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Scenario, ReferenceLoadsToDefaults) {
  const fs::path p = write_temp("reference.toml", scenario_reference());
  const Scenario loaded = Scenario::load(p);
  EXPECT_EQ(loaded.to_json(), Scenario::defaults().to_json());
  EXPECT_DOUBLE_EQ(loaded.number("earth.radius_km"), 6378.3);
  EXPECT_EQ(loaded.strings("materials.assign").front(), "*=lambertian:0.04");
}

TEST(Scenario, UnknownKeyNamesFileLineAndKey) {
  const std::string e = load_error("[pst]\nrays = 1000\n\n[earth]\nalbedo_typo = 0.3\n");
  EXPECT_THAT(e, HasSubstr("bad.toml:5"));
  EXPECT_THAT(e, HasSubstr("earth.albedo_typo"));
  EXPECT_THAT(load_error("[nosuch]\nx = 1\n"), HasSubstr("unknown key 'nosuch'"));
}

TEST(Scenario, WrongTypeRangeAndChoiceAreRefused) {
  EXPECT_THAT(load_error("[orbit]\naltitude_km = \"high\"\n"), HasSubstr("bad.toml:2: key 'orbit.altitude_km': expected a number"));
  EXPECT_THAT(load_error("[orbit]\naltitude_km = -5.0\n"), HasSubstr("out of range"));
  EXPECT_THAT(load_error("[pst]\nmethod = \"magic\"\n"), HasSubstr("not one of: forward, adjoint"));
  EXPECT_THAT(load_error("[pst]\nrays = 1.5\n"), HasSubstr("expected an integer"));
  EXPECT_THAT(load_error("[pst\nrays = 1\n"), HasSubstr("bad.toml:1"));
  EXPECT_THAT(load_error("[earth]\nuniform_reflectance = nan\n"), HasSubstr("must be finite"));
}

TEST(Scenario, GivenValuesPathsAndOverrides) {
  const fs::path p = write_temp("ok.toml", "[baffle]\nmesh = \"meshes/b.obj\"\n[baffle.set]\nvanes = 5\n[pst]\nrays = 1e6\n");
  Scenario s = Scenario::load(p);
  EXPECT_EQ(s.path("baffle.mesh"), p.parent_path() / "meshes/b.obj");
  EXPECT_EQ(s.table("baffle.set").at("vanes"), "5");
  EXPECT_EQ(s.integer("pst.rays"), 1000000);
  EXPECT_TRUE(s.given("pst.rays"));
  EXPECT_FALSE(s.given("pst.method"));
  EXPECT_EQ(s.origin("pst.rays"), p.string() + ":6");
  s.set("pst.method", "\"forward\"");
  EXPECT_EQ(s.string("pst.method"), "forward");
  EXPECT_THROW(s.set("pst.nonsense", "1"), InputError);
  EXPECT_THROW(s.set("pst.rays", "0"), InputError);
  EXPECT_FALSE(s.has("focal_plane.slit_width_deg"));
}

}  // namespace
}  // namespace stray::study
