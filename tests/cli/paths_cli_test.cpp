// `stray paths` end to end (docs/cli.md): the glTF scene re-imports with assimp with one line per
// path segment and the baffle's triangles; the CSV holds every vertex of every kept path; the JSON
// agrees with both; `stray pst --method forward` gives the same PST for the same seed; bad input
// exits 2 naming the cause and writes nothing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <nlohmann/json.hpp>

#include "cli/cli_run.h"

namespace stray::test {
namespace {

namespace fs = std::filesystem;
const fs::path kScenario = fs::path(STRAY_SOURCE_DIR) / "tests" / "cli" / "scenarios" / "fast_starmapper.toml";

TEST(PathsCli, SceneCsvAndJsonAgreeAndThePstIsTheForwardOne) {
  const fs::path dir = scratch_dir("paths");
  const CliRun r = run_stray("paths --scenario '" + kScenario.string() + "' --theta-deg 40 --top 12 --rays 30000 --out '" +
                             (dir / "p.glb").string() + "' --csv '" + (dir / "p.csv").string() + "' --plot '" +
                             (dir / "p.png").string() + "' --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("paths").size(), 12u);
  std::size_t vertices = 0, segments = 0;
  double share = 0;
  for (const auto& p : j.at("paths")) {
    const std::size_t n = p.at("vertices_mm").size();
    EXPECT_EQ(n, p.at("order").get<std::size_t>() + 2);
    EXPECT_EQ(p.at("parts").size(), p.at("order").get<std::size_t>());
    EXPECT_NEAR(p.at("vertices_mm").back()[2].get<double>(), 0.0, 1e-9);  // ends in the aperture plane
    vertices += n;
    segments += n - 1;
    share += p.at("pst").get<double>();
  }
  EXPECT_NEAR(share / j.at("pst").get<double>(), j.at("top_share").get<double>(), 1e-9);
  EXPECT_GT(j.at("top_share").get<double>(), 0.0);
  EXPECT_LT(j.at("top_share").get<double>(), 1.0);
  // The CSV: one row per vertex.
  const auto rows = read_csv_rows(dir / "p.csv");
  EXPECT_EQ(rows.size(), vertices);
  EXPECT_EQ(rows.front().at("path_rank"), "1");
  EXPECT_EQ(rows.front().at("part"), "source");
  EXPECT_EQ(rows.back().at("part"), "receiver");
  // The scene: the baffle's triangles and the receiver disk, and one line per segment.
  Assimp::Importer importer;
  const aiScene* s = importer.ReadFile((dir / "p.glb").string(), 0);
  ASSERT_NE(s, nullptr) << importer.GetErrorString();
  std::size_t lines = 0;
  bool receiver = false;
  for (unsigned i = 0; i < s->mNumMeshes; ++i) {
    if (s->mMeshes[i]->mPrimitiveTypes == aiPrimitiveType_LINE) lines += s->mMeshes[i]->mNumFaces;
    receiver = receiver || std::string(s->mMeshes[i]->mName.C_Str()) == "receiver";
  }
  EXPECT_EQ(lines, segments);
  EXPECT_TRUE(receiver);
  EXPECT_GT(fs::file_size(dir / "p.png"), 1000u);
  // The same forward paths as `stray pst --method forward` (same seed, one angle).
  const CliRun pst = run_stray("pst --scenario '" + kScenario.string() + "' --angles 40 --method forward --rays 30000 --json");
  ASSERT_EQ(pst.code, 0) << pst.err;
  const nlohmann::json q = nlohmann::json::parse(pst.out);
  EXPECT_EQ(q.at("points")[0].at("pst").get<double>(), j.at("pst").get<double>());
}

TEST(PathsCli, BadInputExitsTwoAndWritesNothing) {
  const fs::path dir = scratch_dir("paths_bad");
  const std::string scenario = "--scenario '" + kScenario.string() + "' ";
  const std::string out = " --out '" + (dir / "p.glb").string() + "'";
  struct Case {
    std::string args, says;
  };
  const Case cases[] = {
      {scenario + out, "--theta-deg"},
      {scenario + "--theta-deg 95" + out, "--theta-deg"},
      {scenario + "--theta-deg 30 --out '" + (dir / "p.obj").string() + "'", ".glb or .gltf"},
      {scenario + "--theta-deg 30", "nothing to write"},
      {"--theta-deg 30 --baffle nowhere.obj --material '*=absorber'" + out, "nowhere.obj"},
      {"--theta-deg 30 --baffle nowhere.obj --receiver focal --material '*=absorber'" + out, "--receiver focal"},
      {scenario + "--theta-deg 30 --top 0" + out, "--top"},
  };
  for (const Case& c : cases) {
    const CliRun r = run_stray("paths " + c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_TRUE(files_in(dir).empty()) << c.args;
  }
}

}  // namespace
}  // namespace stray::test
