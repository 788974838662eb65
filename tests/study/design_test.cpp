// The pieces of `stray design` that need no tracing (study/design_space.h, design_figures.h,
// Scenario::to_toml).
// - The continuous required elevation: for an exit irradiance falling exponentially with the
//   elevation, E(φ) = E0 exp(−k φ), log E is linear in φ, so the interpolation (and the
//   extrapolation beyond the grid) must give the exact crossing φ* = ln(E0/E_req)/k; its 1σ must
//   equal the derivatives of φ* with respect to the two bracketing values times their 1σ, added
//   in absolute value (the two are correlated through one PST curve; checked against a finite
//   difference).
// - The design space: each kind of variable is written where it belongs (baffle.set, the
//   materials.assign rule, the lens_scatter term), starts at the scenario's own value, and bad
//   variables and constraints are refused naming the flag and the key.
// - Scenario::to_toml loads back, from another folder, to the same scenario.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "study/design_figures.h"
#include "study/design_space.h"
#include "study/scenario.h"
#include "test_scratch.h"

namespace stray::study {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::vector<AlbedoCase> exponential_cases(double e0, double k, double rel_err, double altitude_km = 500) {
  std::vector<AlbedoCase> cases;
  for (double phi : {35.0, 20.0, 30.0, 25.0}) {  // any order
    AlbedoCase c;
    c.altitude_km = altitude_km;
    c.elevation_deg = phi;
    c.exit.irradiance_w_m2 = e0 * std::exp(-k * phi);
    c.exit.error_w_m2 = rel_err * c.exit.irradiance_w_m2;
    cases.push_back(c);
  }
  // Another altitude that must be ignored.
  AlbedoCase other;
  other.altitude_km = altitude_km + 100;
  other.elevation_deg = 20;
  other.exit.irradiance_w_m2 = 1.0;
  cases.push_back(other);
  return cases;
}

TEST(DesignFigures, RequiredElevationIsTheExactCrossingOfALogLinearIrradiance) {
  const double e0 = 1e-3, k = 0.3;
  const auto cases = exponential_cases(e0, k, 0.02);
  for (double phi_true : {27.3, 21.0, 34.9, 17.5, 37.0}) {  // inside, near the ends, below and above the grid
    const double req = e0 * std::exp(-k * phi_true);
    const auto f = continuous_required_elevation(cases, 500, req);
    ASSERT_TRUE(f.has_value());
    EXPECT_NEAR(f->value, phi_true, 1e-9) << phi_true;
    EXPECT_GT(f->err, 0.0);
  }
  // Far beyond the grid the line still holds, up to the zenith.
  EXPECT_NEAR(continuous_required_elevation(cases, 500, e0 * std::exp(-k * 75))->value, 75.0, 1e-9);
  EXPECT_NEAR(continuous_required_elevation(cases, 500, e0 * std::exp(-k * 0))->value, 0.0, 1e-9);
  EXPECT_NEAR(continuous_required_elevation(cases, 500, e0 * std::exp(-k * 200))->value, 90.0, 1e-9);
  EXPECT_FALSE(continuous_required_elevation(cases, 700, 1e-6).has_value());  // no such altitude
}

TEST(DesignFigures, RequiredElevationErrorIsTheDerivativeTimesTheBracketErrors) {
  const double e0 = 1e-3, k = 0.3, rel = 0.05;
  const double req = e0 * std::exp(-k * 27.3);
  const auto cases = exponential_cases(e0, k, rel);
  const double sigma = continuous_required_elevation(cases, 500, req)->err;
  // Finite differences: move E(25) and E(30) by their 1σ in turn.
  auto moved = [&](double phi, double factor) {
    auto c = cases;
    for (auto& x : c)
      if (x.altitude_km == 500 && x.elevation_deg == phi) x.exit.irradiance_w_m2 *= factor;
    return continuous_required_elevation(c, 500, req)->value;
  };
  const double h = 1e-6;
  const double d25 = (moved(25, std::exp(h)) - moved(25, std::exp(-h))) / (2 * h) * rel;
  const double d30 = (moved(30, std::exp(h)) - moved(30, std::exp(-h))) / (2 * h) * rel;
  EXPECT_NEAR(sigma, std::abs(d25) + std::abs(d30), 1e-6 * sigma);  // fully correlated
}

TEST(DesignSpace, EachKindOfVariableLandsInItsKeyAndStartsAtTheScenarioValue) {
  const Scenario base = Scenario::defaults();
  const std::vector<DesignVariable> vars = {parse_design_variable("length_mm=200:320", base),
                                            parse_design_variable("reflectance:*=0.01:0.04", base),
                                            parse_design_variable("cl_level=100:500", base),
                                            parse_design_variable("vanes=2:6", base)};
  EXPECT_FALSE(vars[0].integer);
  EXPECT_EQ(vars[0].unit, "mm");
  EXPECT_EQ(vars[1].kind, DesignVariable::Kind::reflectance);
  EXPECT_EQ(vars[2].kind, DesignVariable::Kind::optics);
  EXPECT_TRUE(vars[3].integer);
  const auto start = design_start(base, vars);
  ASSERT_EQ(start.size(), 4u);
  EXPECT_DOUBLE_EQ(*start[0].value, 250.0);  // the vaned preset's default length
  EXPECT_DOUBLE_EQ(*start[1].value, 0.04);   // *=lambertian:0.04
  EXPECT_DOUBLE_EQ(*start[2].value, 300.0);  // roughness:1,6+cl:300
  for (int i : {0, 1, 2}) EXPECT_TRUE(start[i].exact) << i;
  ASSERT_TRUE(start[3].value.has_value());   // vanes = auto: the classic construction's count,
  EXPECT_GE(*start[3].value, 1.0);
  EXPECT_FALSE(start[3].exact);              // which an even spacing of that count is not
  const Scenario s = apply_design(base, vars, {262.5, 0.015, 420, 4.4});
  EXPECT_EQ(s.table("baffle.set").at("length_mm"), "262.5");
  EXPECT_EQ(s.table("baffle.set").at("vanes"), "4");  // whole
  EXPECT_EQ(s.strings("materials.assign").front(), "*=lambertian:0.015");
  EXPECT_EQ(s.string("optics.lens_scatter"), "roughness:1,6+cl:420");
}

// The InputError message of `parse(text)`, or "no error".
template <class Parse>
std::string error_of(Parse parse, const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(DesignSpace, BadVariablesAndConstraintsAreRefusedNamingTheKey) {
  const Scenario base = Scenario::defaults();
  auto error = [&](const std::string& text) {
    return error_of([&](const std::string& t) { parse_design_variable(t, base); }, text);
  };
  EXPECT_THAT(error("no_such_key=1:2"), HasSubstr("--vary no_such_key: not a baffle generator key"));
  EXPECT_THAT(error("length_mm=300:200"), HasSubstr("MIN 300 must be below MAX 200"));
  EXPECT_THAT(error("length_mm=200"), HasSubstr("is not MIN:MAX"));
  EXPECT_THAT(error("length_mm=a:300"), HasSubstr("'a' is not a number"));
  EXPECT_THAT(error("vanes=2.5:6"), HasSubstr("whole-number bounds"));
  EXPECT_THAT(error("front_radius_mm=60:70"), HasSubstr("not used by preset vaned"));
  EXPECT_THAT(error("reflectance:vane_*=0.01:0.04"), HasSubstr("no materials.assign rule has the pattern 'vane_*'"));
  EXPECT_THAT(error("reflectance:*=0.01:1.5"), HasSubstr("must lie in [0, 1]"));
  EXPECT_THAT(error("field_x_deg=2:4"), HasSubstr("a requirement of the sensor"));
  auto cerror = [&](const std::string& text) {
    return error_of([](const std::string& t) { parse_design_constraint(t); }, text);
  };
  EXPECT_THAT(cerror("mass<=3"), HasSubstr("--constraint mass: unknown"));
  EXPECT_THAT(cerror("pst-exit<=1e-6"), HasSubstr("give the angle"));
  EXPECT_THAT(cerror("pst-exit@200<=1e-6"), HasSubstr("[0, 180]"));
  EXPECT_THAT(cerror("length_mm=300"), HasSubstr("expected NAME<=LIMIT"));
  EXPECT_THAT(cerror("exit<=-1"), HasSubstr("must be positive"));
  const DesignConstraint c = parse_design_constraint("pst-exit@60<=1e-8");
  EXPECT_EQ(c.name, "pst-exit");
  EXPECT_DOUBLE_EQ(*c.at_deg, 60.0);
  EXPECT_DOUBLE_EQ(c.limit, 1e-8);
}

TEST(ScenarioToml, LoadsBackFromAnotherFolderToTheSameScenario) {
  const fs::path dir = stray::testing::scratch_dir("design_test");
  const fs::path grid = dir / "grid.csv";
  std::ofstream(grid) << "0.3\n";
  const fs::path file = dir / "s.toml";
  std::ofstream(file) << "[baffle]\npreset = \"two-stage\"\n[baffle.set]\nlength_mm = 280\nvanes = \"auto\"\n"
                         "[materials]\nassign = [\"vane_*=lambertian:0.01\", \"*=abg:1e-3,1e-2,2\"]\n"
                         "[pst]\nangles_deg = \"0:60:2\"\nrays = 1234\nazimuths_deg = [0.0, 45.5]\n"
                         "[earth]\nreflectance = \"file\"\ngrid_file = \"grid.csv\"\ngrid_percent = true\n"
                         "[optics]\nlens_scatter = \"roughness:2+cl:250\"\n";
  const Scenario a = Scenario::load(file);
  const fs::path other = dir / "elsewhere";
  fs::create_directories(other);
  const Scenario b = Scenario::parse(a.to_toml(), other / "copy.toml");
  nlohmann::json ja = a.to_json(), jb = b.to_json();
  EXPECT_EQ(b.path("earth.grid_file"), fs::absolute(grid));
  ja.erase("earth.grid_file");
  jb.erase("earth.grid_file");
  EXPECT_EQ(ja, jb);
  EXPECT_TRUE(b.given("pst.rays"));
  EXPECT_FALSE(b.given("orbit.samples"));  // only the given keys are written
  fs::remove_all(dir);
}

}  // namespace
}  // namespace stray::study
