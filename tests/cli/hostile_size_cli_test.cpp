// Hostile sizes (issue 18): an input announcing or holding far more than a star sensor needs
// (1e8 triangles, 6.5e8 grid cells, a 4 GiB line or lens file, 1e12 rays, 1e9 orbit samples) is refused up
// front with exit 2 and the limit named (flag or key), no output file and no temporary left, and
// the refusing process stays small: its own peak RSS (wait4, tests/cli/measured_run.h) below
// 300 MB, where reading such a file would take gigabytes. The files are made cheaply: a binary STL
// or PLY header with a short body, a TOMS header alone, sparse files (ftruncate: 4 GiB of NUL
// bytes that take no disk), or a small file with the limit flag set low. One table row per case,
// as tests/cli/bad_input_cli_test.cpp; README.md "Bad input and interruption" lists them.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "cli/cli_run.h"
#include "cli/measured_run.h"
#include "cli/test_obj.h"

namespace {

namespace fs = std::filesystem;

struct Hostile {
  std::string name;
  std::function<void(const fs::path& dir)> write;  // the inputs, into the scratch folder
  std::string args;                                 // {dir} = the scratch folder
  std::vector<std::string> message;                 // substrings stderr must contain
  std::string output;                               // path under {dir} that must not exist ("" = stdout empty)
};
void PrintTo(const Hostile& row, std::ostream* os) { *os << row.name; }

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// A sparse file of `bytes` NUL bytes: one line of 4 GiB for a line reader, no disk used.
void write_sparse(const fs::path& p, std::uintmax_t bytes) {
  std::ofstream(p, std::ios::binary).close();
  fs::resize_file(p, bytes);
}
constexpr std::uintmax_t k4GiB = std::uintmax_t{4} << 30;

// A binary STL whose header announces `count` triangles over a body of one facet.
void write_stl_header(const fs::path& p, std::uint32_t count) {
  std::string bytes(80, '\0');
  bytes.append(reinterpret_cast<const char*>(&count), 4);
  bytes.append(50, '\0');
  write_text(p, bytes);
}

// An N-gon tube (2N triangles) as OBJ and as ASCII STL.
std::string tube_obj(int facets) {
  std::ostringstream f;
  stray::test::write_obj_tube(f, 20.0, 100.0, facets);
  return f.str();
}
std::string tube_ascii_stl(int facets) {
  std::ostringstream f;
  f << "solid tube\n";
  const double pi = 3.14159265358979323846;
  auto vertex = [&](int i, double z) {
    const double a = 2 * pi * (i % facets) / facets;
    f << "      vertex " << 20 * std::cos(a) << " " << 20 * std::sin(a) << " " << z << "\n";
  };
  for (int i = 0; i < facets; ++i)
    for (int t = 0; t < 2; ++t) {
      f << "  facet normal 0 0 0\n    outer loop\n";
      if (t == 0) vertex(i, 0), vertex(i + 1, 0), vertex(i + 1, 100);
      else vertex(i, 0), vertex(i + 1, 100), vertex(i, 100);
      f << "    endloop\n  endfacet\n";
    }
  f << "endsolid tube\n";
  return f.str();
}

// A TOMS level-3 header announcing 36000 × 18000 cells (0.01° steps: the reader's per-axis
// maximum), with one value line.
std::string toms_header_650m() {
  return " hostile header\n"
         " Longitudes:  36000 bins centered on 179.995 W to 179.995 E  (0.01 degree steps)  \n"
         " Latitudes :  18000 bins centered on  89.995 S to  89.995 N  (0.01 degree steps)  \n"
         "  30 30 30\n";
}

std::string csv_grid(int rows, int columns) {
  std::string row;
  for (int c = 0; c < columns; ++c) row += c ? ",0.3" : "0.3";
  std::string all;
  for (int r = 0; r < rows; ++r) all += row + "\n";
  return all;
}

std::string star_csv(int stars) {
  std::string s = "ra_deg,dec_deg,vmag\n";
  for (int i = 0; i < stars; ++i) s += std::to_string(i % 360) + "," + std::to_string(i % 180 - 89) + ",5.0\n";
  return s;
}

const std::string kPstMesh = "pst --material '*=absorber' --angles 0 --rays 1000 --out {dir}/pst.csv --baffle ";
const std::string kAlbedoGrid = "albedo --altitude-km 500 --elevation-deg 30 --step-deg 2 --spectrum {dir}/spectrum.csv --grid ";
const std::string kRun = "run {dir}/s.toml --quick --out {dir}/out";

std::vector<Hostile> rows() {
  return {
      // --- meshes: checked before assimp reads the file ---
      {"BinaryStlHeaderAnnounces1e8", [](const fs::path& d) { write_stl_header(d / "big.stl", 100'000'000); },
       kPstMesh + "{dir}/big.stl", {"big.stl", "announces 100000000 triangles", "--max-triangles", "10000000"}, "pst.csv"},
      {"BinaryStlHeaderInspect", [](const fs::path& d) { write_stl_header(d / "big.stl", 100'000'000); },
       "baffle inspect {dir}/big.stl --json", {"big.stl", "100000000", "--max-triangles"}, ""},
      {"PlyHeaderAnnounces1e8Faces",
       [](const fs::path& d) {
         write_text(d / "big.ply",
                    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 100000000\nproperty list uchar int vertex_indices\nend_header\n"
                    "0 0 0\n10 0 0\n0 10 0\n3 0 1 2\n");
       },
       kPstMesh + "{dir}/big.ply", {"big.ply", "line 7", "100000000 faces", "--max-triangles"}, "pst.csv"},
      {"PlyHeaderAnnounces1e9Vertices",
       [](const fs::path& d) {
         write_text(d / "big.ply",
                    "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\n"
                    "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                    "end_header\n");
       },
       kPstMesh + "{dir}/big.ply", {"big.ply", "line 3", "1000000000 vertices", "--max-triangles"}, "pst.csv"},
      {"ObjAboveALowLimit", [](const fs::path& d) { write_text(d / "tube.obj", tube_obj(1000)); },
       "--max-triangles 1000 " + kPstMesh + "{dir}/tube.obj",
       {"tube.obj", "line 3002", "more than 1000 triangles", "--max-triangles"}, "pst.csv"},
      {"AsciiStlAboveALowLimit", [](const fs::path& d) { write_text(d / "tube.stl", tube_ascii_stl(1000)); },
       "--max-triangles 1000 " + kPstMesh + "{dir}/tube.stl", {"tube.stl", "more than 1000 facets", "--max-triangles"},
       "pst.csv"},
      {"ObjSparse4GiBLine", [](const fs::path& d) { write_sparse(d / "huge.obj", k4GiB); }, kPstMesh + "{dir}/huge.obj",
       {"huge.obj", "line 1", "longer than 1048576 characters"}, "pst.csv"},
      {"GlbSparse4GiBFile", [](const fs::path& d) { write_sparse(d / "huge.glb", k4GiB); }, kPstMesh + "{dir}/huge.glb",
       {"huge.glb", "4294967296 bytes", "50 bytes per allowed triangle", "--max-triangles"}, "pst.csv"},
      {"ScenarioMeshAboveALowLimit",
       [](const fs::path& d) {
         write_stl_header(d / "big.stl", 100'000'000);
         write_text(d / "s.toml", "[baffle]\nmesh = \"big.stl\"\n[pst]\nexclusion_angle_deg = 30\n");
       },
       kRun, {"big.stl", "announces 100000000 triangles", "--max-triangles"}, "out"},
      // --- reflectance grids ---
      {"TomsHeaderAnnounces6e8Cells", [](const fs::path& d) { write_text(d / "big.toms", toms_header_650m()); },
       kAlbedoGrid + "{dir}/big.toms", {"big.toms", "line 3", "648000000 cells", "--max-grid-cells", "100000000"},
       "spectrum.csv"},
      {"CsvGridAboveALowLimit", [](const fs::path& d) { write_text(d / "g.csv", csv_grid(100, 200)); },
       "--max-grid-cells 10000 " + kAlbedoGrid + "{dir}/g.csv",
       {"g.csv", "line 51", "more than 10000 cells", "--max-grid-cells"}, "spectrum.csv"},
      {"CsvGridSparse4GiBLine", [](const fs::path& d) { write_sparse(d / "huge.csv", k4GiB); },
       kAlbedoGrid + "{dir}/huge.csv", {"huge.csv", "line 1", "longer than 16777216 characters"}, "spectrum.csv"},
      // --- star catalogues ---
      {"CatalogAboveALowLimit", [](const fs::path& d) { write_text(d / "stars.csv", star_csv(2000)); },
       "--max-stars 1000 starmap scan --catalog {dir}/stars.csv --json",
       {"stars.csv", "line 1002", "more than 1000 stars", "--max-stars"}, ""},
      {"CatalogSparse4GiBLine", [](const fs::path& d) { write_sparse(d / "huge.bsc", k4GiB); },
       "starmap scan --catalog {dir}/huge.bsc --json", {"huge.bsc", "line 1", "longer than 65536 characters"}, ""},
      // --- the small text inputs: a PST curve, a lens file, a lens scatter table ---
      {"PstCurveSparse4GiBLine", [](const fs::path& d) { write_sparse(d / "huge_pst.csv", k4GiB); },
       "albedo --uniform 0.3 --altitude-km 500 --elevation-deg 30 --step-deg 2 --pst {dir}/huge_pst.csv --json",
       {"huge_pst.csv", "line 1", "longer than 65536 characters"}, ""},
      {"LensFileSparse4GiB", [](const fs::path& d) { write_sparse(d / "huge.zmx", k4GiB); },
       "optics inspect {dir}/huge.zmx --json", {"huge.zmx", "4294967296 bytes", "64 MiB"}, ""},
      {"LensScatterTableSparse4GiBLine",
       [](const fs::path& d) {
         write_sparse(d / "huge_bsdf.csv", k4GiB);
         write_text(d / "tube.obj", tube_obj(16));
       },
       "pst --baffle {dir}/tube.obj --material '*=absorber' --angles 0 --receiver focal --lens-scatter "
       "table:{dir}/huge_bsdf.csv --rays 100 --out {dir}/pst.csv",
       {"huge_bsdf.csv", "1", "longer than 4096 characters"}, "pst.csv"},
      // --- counts ---
      {"PstRays1e12", [](const fs::path& d) { write_text(d / "tube.obj", tube_obj(16)); },
       "pst --baffle {dir}/tube.obj --material '*=absorber' --angles 0 --rays 1e12 --out {dir}/pst.csv",
       {"--rays", "10000000000"}, "pst.csv"},
      {"ScenarioRays1e12", [](const fs::path& d) { write_text(d / "s.toml", "[pst]\nrays = 1000000000000\n"); }, kRun,
       {"s.toml:2", "pst.rays", "10000000000"}, "out"},
      {"ScenarioOrbitSamples1e9", [](const fs::path& d) { write_text(d / "s.toml", "[orbit]\nsamples = 1000000000\n"); },
       kRun, {"s.toml:2", "orbit.samples", "100000"}, "out"},
      {"AlbedoOrbitSamples1e9", nullptr,
       "albedo orbit --uniform 0.3 --samples 1000000000 --out {dir}/orbit.csv", {"--samples", "100000"}, "orbit.csv"},
      {"AlbedoOrbitSpinPhases1e9", nullptr,
       "albedo orbit --uniform 0.3 --attitude spin --spin-phases 1000000000 --out {dir}/orbit.csv",
       {"--spin-phases", "3600"}, "orbit.csv"},
      {"AlbedoStepFinerThanTheLimit", nullptr,
       "albedo --uniform 0.3 --altitude-km 500 --elevation-deg 30 --step-deg 0.00001 --spectrum {dir}/spectrum.csv",
       {"--step-deg", "0.001"}, "spectrum.csv"},
      {"MaxTrianglesZero", nullptr, "--max-triangles 0 baffle inspect {dir}/none.obj", {"--max-triangles", "not in range"},
       ""},
  };
}

class HostileSizeCli : public ::testing::TestWithParam<Hostile> {};

TEST_P(HostileSizeCli, RefusedUpFrontWithTheLimitNamedAndSmallMemory) {
  const Hostile& row = GetParam();
  // Named for the row (the test's own name holds a '/', which would leave a parent folder behind).
  const fs::path dir = fs::temp_directory_path() / ("stray_hostile_size_" + row.name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  if (row.write) row.write(dir);
  std::vector<std::string> inputs;
  for (const auto& e : fs::directory_iterator(dir)) inputs.push_back(e.path().filename().string());
  const std::string args = stray::test::substitute(row.args, "{dir}", dir.string());
  const stray::test::MeasuredRun r = stray::test::run_stray_measured("--threads 2 " + args, {}, dir);
  stray::test::expect_refused(r.code, r.out, r.err, args, row.message, dir, row.output);
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    EXPECT_NE(std::find(inputs.begin(), inputs.end(), name), inputs.end()) << "left behind: " << name;
  }
  // The refusal reads a header or a bounded line, never the announced size. AddressSanitizer's
  // shadow memory makes any process large (STRAY_SANITIZED=1: no bound).
  if (!std::getenv("STRAY_SANITIZED")) {
    EXPECT_LT(r.peak_rss_mb, 300.0) << args;
  }
  EXPECT_LT(r.seconds, 30.0) << args;
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Rows, HostileSizeCli, ::testing::ValuesIn(rows()),
                         [](const ::testing::TestParamInfo<Hostile>& info) { return info.param.name; });

// The Earth source of `render --scenario` (and the Python focal_map) holds one 80-byte cell per
// integration cell: 0.01° over the 81° cap seen from GEO looking down made ~1.7e8 cells, 23 GB and
// std::bad_alloc (exit 1). It stops at 2e7 cells with exit 2 naming earth.step_deg: ~3 GB at the
// refusal, so this row has its own bound (and none under AddressSanitizer, which it would triple).
TEST(HostileSizeCli, EarthSourceOfAFineStepFromGeoIsRefused) {
  if (std::getenv("STRAY_SANITIZED")) GTEST_SKIP() << "~3 GB before the refusal; tripled by ASan";
  const fs::path dir = stray::test::scratch_dir("stray_hostile_size_geo");
  write_text(dir / "geo.toml",
             "[earth]\nstep_deg = 0.01\n[albedo]\naltitudes_km = \"35786\"\nelevations_deg = \"-80\"\n");
  const stray::test::MeasuredRun r = stray::test::run_stray_measured(
      "--threads 2 render --scenario " + (dir / "geo.toml").string() + " --rays 1000 --out " + (dir / "g.png").string(),
      {}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("earth.step_deg"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("more than 20000000 cells"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "g.png"));
  EXPECT_LT(r.peak_rss_mb, 4000.0);
  fs::remove_all(dir);
}

// Below the limits the same kinds of input are read as before: the limit flag does not change a
// result, and the defaults leave a fine baffle far inside.
TEST(HostileSizeCli, InputsAtTheLimitAreAccepted) {
  const fs::path dir = stray::test::scratch_dir("stray_hostile_size_ok");
  write_text(dir / "tube.obj", tube_obj(500));  // 1000 triangles
  write_text(dir / "tube.stl", tube_ascii_stl(500));
  write_text(dir / "g.csv", csv_grid(50, 200));  // 10000 cells
  write_text(dir / "stars.csv", star_csv(1000));
  for (const std::string mesh : {"tube.obj", "tube.stl"}) {
    const auto r = stray::test::run_stray("--max-triangles 1000 baffle inspect " + (dir / mesh).string() + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out).at("triangles").get<int>(), 1000) << r.out;
  }
  const auto g = stray::test::run_stray("--max-grid-cells 10000 albedo --grid " + (dir / "g.csv").string() +
                                        " --altitude-km 500 --elevation-deg 30 --step-deg 2 --json");
  EXPECT_EQ(g.code, 0) << g.err;
  const auto s = stray::test::run_stray("--max-stars 1000 starmap scan --catalog " + (dir / "stars.csv").string() + " --json");
  EXPECT_EQ(s.code, 0) << s.err;
  fs::remove_all(dir);
}

}  // namespace
