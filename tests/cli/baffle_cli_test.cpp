// End-to-end `stray baffle generate` → `stray baffle inspect --json` on the built executable.
// Expected: the default vaned baffle is written (exit 0) and read back with one part per vane
// plus `tube` and `entrance_lip`, the part triangle counts adding up to `triangles`, no open edge,
// no degenerate triangle and bbox_mm z from 0 to length_mm; its generate --json stops list names
// exactly the vanes inspect finds. Bad input exits 2 with the file/key named on stderr, and no
// output file (nor temporary) is left behind.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_run.h"

namespace {
namespace fs = std::filesystem;


fs::path scratch() { return stray::test::scratch_dir("stray_baffle_cli"); }

using stray::test::slurp;

using stray::test::CliRun;
CliRun run(const fs::path& dir, const std::string& args) { return stray::test::run_stray(args, dir); }

using stray::test::files_in;

TEST(BaffleCli, GenerateThenInspect) {
  const fs::path dir = scratch();
  const CliRun gen = run(dir, "baffle generate --preset vaned --out b.obj --json");
  ASSERT_EQ(gen.code, 0) << gen.err;
  const auto g = nlohmann::json::parse(gen.out);
  ASSERT_TRUE(fs::exists(dir / "b.obj"));
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"b.obj"});

  const CliRun ins = run(dir, "baffle inspect b.obj --json");
  ASSERT_EQ(ins.code, 0) << ins.err;
  const auto j = nlohmann::json::parse(ins.out);
  std::size_t sum = 0, vanes = 0;
  std::vector<std::string> names;
  for (const auto& p : j.at("parts")) {
    names.push_back(p.at("name"));
    sum += p.at("triangles").get<std::size_t>();
    if (names.back().rfind("vane_", 0) == 0) ++vanes;
  }
  EXPECT_EQ(sum, j.at("triangles").get<std::size_t>());
  EXPECT_EQ(names.at(0), "tube");
  EXPECT_EQ(names.at(1), "entrance_lip");
  std::size_t stop_vanes = 0;
  for (const auto& s : g.at("stops")) {
    const std::string name = s.at("name");
    if (name.rfind("vane_", 0) != 0) continue;
    ++stop_vanes;
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
  EXPECT_GE(vanes, 2u);
  EXPECT_EQ(vanes, stop_vanes);  // one part per vane
  EXPECT_EQ(names.size(), vanes + 2);
  EXPECT_EQ(j.at("open_edges").get<int>(), 0);
  EXPECT_EQ(j.at("degenerate_triangles").get<int>(), 0);
  const auto box = j.at("bbox_mm");
  ASSERT_EQ(box.size(), 6u);
  EXPECT_NEAR(box[2].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(box[5].get<double>(), g.at("length_mm").get<double>(), 1e-3);

  // Without --json: a table with units.
  const CliRun table = run(dir, "baffle inspect b.obj");
  EXPECT_EQ(table.code, 0);
  EXPECT_NE(table.out.find("bbox_mm"), std::string::npos);
  EXPECT_NE(table.out.find("vane_1"), std::string::npos);
}

TEST(BaffleCli, DefaultMatchesCommittedAsset) {
  // The committed default starmapper baffle is exactly what `generate --preset vaned` writes.
  const fs::path dir = scratch();
  ASSERT_EQ(run(dir, "baffle generate --preset vaned --out b.obj").code, 0);
  EXPECT_EQ(slurp(dir / "b.obj"), slurp(fs::path(STRAY_SOURCE_DIR) / "assets/baffles/starmapper_default.obj"));
}

TEST(BaffleCli, MalformedMeshExitsTwo) {
  const fs::path dir = scratch();
  std::ofstream(dir / "cut.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nv 0.5 0";
  const CliRun r = run(dir, "baffle inspect cut.obj --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cut.obj"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"cut.obj"});
}

TEST(BaffleCli, BadGenerateLeavesNoFile) {
  const fs::path dir = scratch();
  const CliRun key = run(dir, "baffle generate --preset vaned --set vane_count=3 --out b.obj");
  EXPECT_EQ(key.code, 2);
  EXPECT_NE(key.err.find("vane_count"), std::string::npos) << key.err;
  const CliRun value = run(dir, "baffle generate --preset vaned --set radius_mm=-1 --out b.obj");
  EXPECT_EQ(value.code, 2);
  EXPECT_NE(value.err.find("radius_mm"), std::string::npos) << value.err;
  const CliRun ext = run(dir, "baffle generate --preset tube --out b.xyz");
  EXPECT_EQ(ext.code, 2);
  EXPECT_NE(ext.err.find("b.xyz"), std::string::npos) << ext.err;
  const CliRun preset = run(dir, "baffle generate --preset cone --out b.obj");
  EXPECT_EQ(preset.code, 2);
  EXPECT_TRUE(fs::is_empty(dir)) << files_in(dir).size() << " files left";
}

TEST(BaffleCli, HelpListsEveryKey) {
  const fs::path dir = scratch();
  const CliRun r = run(dir, "baffle generate --help");
  EXPECT_EQ(r.code, 0);
  for (const char* key : {"radius_mm", "length_mm", "wall_mm", "vanes", "vane_aperture_mm", "exit_radius_mm",
                          "field_half_angle_deg", "exclusion_angle_deg", "segments", "front_radius_mm"})
    EXPECT_NE(r.out.find(key), std::string::npos) << key;
}

}  // namespace
