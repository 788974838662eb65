// Table-driven bad-input suite (issue 9): every reader and every command refuses a bad input with
// exit status 2, a message on stderr naming the file and line (or the flag / key) and the reason,
// and leaves no output file behind (outputs go through the atomic writers and are only written
// after every input is checked). One table row per bad input: the file it writes into a scratch
// folder, the command line ({in} = that file, {dir} = the folder), the substrings stderr must
// contain, and the output path that must not exist afterwards. The physics needs no closed form
// here: a refusal is exact (status 2, no file), so each row can only pass or fail.
//
// Accepted on purpose (tests at the end): inverted normals and non-manifold edges. The tracer
// orients every hit normal against the incoming ray (two-sided surfaces), so flipping the winding
// of every triangle must give bit-identical PSTs; a vane welded to a wall is legitimately
// non-manifold, so such a mesh traces and `baffle inspect` counts the edges.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_run.h"
#include "cli/test_obj.h"

namespace {

namespace fs = std::filesystem;
using stray::test::CliRun;

struct BadInput {
  std::string name;                  // test name
  std::string file;                  // file written into the scratch folder ("" = none)
  std::string content;               // its content
  std::string args;                  // command line: {in} = the file, {dir} = the scratch folder
  std::vector<std::string> message;  // substrings stderr must contain
  std::string output;                // path under {dir} that must not exist afterwards ("" = stdout must be empty)
};

// Printed by GoogleTest (and in ctest's test names) as the row's name, not its bytes.
void PrintTo(const BadInput& row, std::ostream* os) { *os << row.name; }

std::string tube_obj(double scale = 1.0, bool flip = false) {
  std::ostringstream f;
  stray::test::write_obj_tube(f, 20.0 / std::cos(3.14159265358979323846 / 16) * scale, 100.0 * scale, 16);
  std::string s = f.str();
  if (flip) {  // reverse every face's winding: "f a b c" → "f a c b"
    std::istringstream in(s);
    std::string out, line;
    while (std::getline(in, line)) {
      if (line.rfind("f ", 0) == 0) {
        std::istringstream t(line.substr(2));
        std::string a, b, c;
        t >> a >> b >> c;
        line = "f " + a + " " + c + " " + b;
      }
      out += line + "\n";
    }
    s = out;
  }
  return s;
}

// A TOMS level-3 file of 4 × 2 cells of 90° (values by `cell`, trailers unless told otherwise).
std::string toms(const std::string& bad_cell = " 30", bool trailer = true, int header_lon_bins = 4) {
  std::string s = " Day:   1 Jan  1, 2005    EP/TOMS    REFLECTIVITY\n";
  s += " Longitudes:    " + std::to_string(header_lon_bins) +
       " bins centered on 135.000 W to 135.000 E  (90.00 degree steps)  \n";
  s += " Latitudes :    2 bins centered on  45.0   S to  45.0   N  (90.00 degree steps)  \n";
  s += " " + bad_cell + " 30 30 30" + (trailer ? "   lat =  -45.0" : "") + "\n";
  s += "  30 30 30 30" + std::string(trailer ? "   lat =   45.0" : "") + "\n";
  return s;
}

const std::string kPst = "pst --baffle {in} --material '*=absorber' --angles 0:10:5 --rays 200 --out {dir}/pst.csv";
const std::string kTubePst = "pst --baffle {dir}/tube.obj --material '*=absorber' --rays 200 ";
const std::string kGrid = "albedo --grid {in} --altitude-km 500 --elevation-deg 20 --spectrum {dir}/spectrum.csv";
const std::string kCatalog = "starmap scan --catalog {in} --vmax 3.5 --step-deg 10 --json";
const std::string kRun = "run {in} --quick --out {dir}/out";
const std::string kAlbedo = "albedo --uniform 0.3 --spectrum {dir}/spectrum.csv ";

std::vector<BadInput> table() {
  return {
      // --- meshes (assimp import + lint_obj + size checks) ---
      {"MeshEmpty", "empty.obj", "", kPst, {"empty.obj", "empty"}, "pst.csv"},
      {"MeshOnlyComments", "comments.obj", "# nothing here\n", kPst, {"comments.obj", "cannot read mesh"}, "pst.csv"},
      {"MeshTruncated", "cut.obj", tube_obj().substr(0, 400), kPst, {"cut.obj: line 20", "truncated"}, "pst.csv"},
      {"MeshTruncatedFace", "face.obj", "v 0 0 0\nv 10 0 0\nv 0 10 0\nf 1 2\n", kPst,
       {"face.obj: line 4", "face with 2 corners"}, "pst.csv"},
      {"MeshFaceIndexOutOfRange", "index.obj", "v 0 0 0\nv 10 0 0\nv 0 10 0\nf 1 2 7\n", kPst,
       {"index.obj: line 4", "out of range"}, "pst.csv"},
      {"MeshNan", "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 10 0\nf 1 2 3\n", kPst, {"nan.obj: line 2", "not finite"}, "pst.csv"},
      {"MeshInf", "inf.obj", "v 0 0 0\nv 10 0 0\nv 0 1e40 0\nf 1 2 3\n", kPst, {"inf.obj", "not finite"}, "pst.csv"},
      {"MeshHugeCoordinates", "huge.obj", tube_obj(1e30), kPst, {"huge.obj", "huge coordinates", "--units"}, "pst.csv"},
      {"MeshMetresReadAsMm", "metres.obj", tube_obj(1e-3), kPst, {"metres.obj", "too small", "try m"}, "pst.csv"},
      {"MeshMmReadAsMetres", "mm.obj", tube_obj(), kPst + " --units m", {"mm.obj", "beyond 50 m", "try mm"}, "pst.csv"},
      {"MeshPointsOnly", "points.obj", "v 0 0 0\nv 10 0 0\nv 0 10 0\np 1 2 3\n", kPst, {"points.obj", "no triangles"},
       "pst.csv"},
      {"MeshUnknownExtension", "tube.xyz", tube_obj(), kPst, {"tube.xyz", "unknown mesh file extension"}, "pst.csv"},
      {"MeshMissing", "", "", "pst --baffle {dir}/none.obj --material '*=absorber' --angles 0 --out {dir}/pst.csv",
       {"none.obj", "no such file"}, "pst.csv"},
      {"MeshInspectHuge", "huge.obj", tube_obj(1e30), "baffle inspect {in} --json", {"huge.obj", "huge coordinates"}, ""},
      // --- TOMS level-3 grids ---
      {"TomsWrongBinCount", "count.txt", toms(" 30", true, 5), kGrid, {"count.txt: line 2", "do not tile"}, "spectrum.csv"},
      {"TomsMissingRow", "rows.txt", toms().substr(0, toms().rfind("  30 30 30 30")), kGrid,
       {"rows.txt: line 5", "file ends early"}, "spectrum.csv"},
      {"TomsExtraRow", "extra.txt", toms() + "  30 30 30 30   lat =   45.0\n", kGrid,
       {"extra.txt: line 6", "data after the last row"}, "spectrum.csv"},
      {"TomsBadDigit", "digit.txt", toms(" 3x"), kGrid, {"digit.txt: line 4: column 4", "' 3x' is not a 3-digit integer"},
       "spectrum.csv"},
      {"TomsMissingTrailer", "trailer.txt", toms(" 30", false), kGrid, {"trailer.txt: line 4", "missing row trailer"},
       "spectrum.csv"},
      {"TomsWrongTrailer", "wrong.txt", toms().replace(toms().find("-45.0"), 5, " 45.0"), kGrid,
       {"wrong.txt: line 4", "trailer says lat = 45.0"}, "spectrum.csv"},
      {"TomsNegative", "neg.txt", toms("-20"), kGrid, {"neg.txt: line 4: column 2", "negative reflectivity"},
       "spectrum.csv"},
      {"TomsAbove150Percent", "big.txt", toms("151"), kGrid, {"big.txt: line 4: column 2", "exceeds 150 %"},
       "spectrum.csv"},
      {"TomsNan", "nan.txt", toms("nan"), kGrid, {"nan.txt: line 4: column 2", "not a 3-digit integer"}, "spectrum.csv"},
      {"TomsBadHeader", "header.txt", " title\n Longitudes: many\n", kGrid, {"header.txt: line 2", "not a TOMS"},
       "spectrum.csv"},
      // --- CSV grids ---
      {"CsvWrongCount", "count.csv", "0.3,0.3\n0.3\n", kGrid, {"count.csv: line 2", "1 values, but the first row has 2"},
       "spectrum.csv"},
      {"CsvBadDigit", "digit.csv", "0.3,0.3\n0.3,0.3x\n", kGrid, {"digit.csv: line 2: column 2", "not a number"},
       "spectrum.csv"},
      {"CsvEmptyField", "field.csv", "0.3,,0.3\n", kGrid, {"field.csv: line 1: column 2", "not a number"}, "spectrum.csv"},
      {"CsvNegative", "neg.csv", "0.3,-0.1\n0.3,0.3\n", kGrid, {"neg.csv: line 1: column 2", "negative"}, "spectrum.csv"},
      {"CsvAbove150Percent", "big.csv", "0.3,1.6\n0.3,0.3\n", kGrid, {"big.csv: line 1: column 2", "exceeds 1.5"},
       "spectrum.csv"},
      {"CsvPercentAbove150", "pbig.csv", "30,151\n", kGrid + " --grid-units percent",
       {"pbig.csv: line 1: column 2", "exceeds 150"}, "spectrum.csv"},
      {"CsvNan", "nan.csv", "0.3,nan\n", kGrid, {"nan.csv: line 1: column 2", "not a finite number"}, "spectrum.csv"},
      {"CsvEmpty", "empty.csv", "", kGrid, {"empty.csv: line 1", "empty"}, "spectrum.csv"},
      {"CsvBlankLineInside", "blank.csv", "0.3,0.3\n\n0.3,0.3\n", kGrid, {"blank.csv: line 2", "blank line"},
       "spectrum.csv"},
      {"CsvBadUnits", "ok.csv", "0.3\n", kGrid + " --grid-units permille", {"--grid-units", "permille"}, "spectrum.csv"},
      // --- star catalogues ---
      {"CatalogDecOutOfRange", "dec.csv", "ra_deg,dec_deg,vmag\n10,20,3\n10,95,3\n", kCatalog,
       {"dec.csv: line 3", "declination 95"}, ""},
      {"CatalogShortLine", "short.csv", "ra_deg,dec_deg,vmag\n10,20,3\n10,20\n", kCatalog,
       {"short.csv: line 3", "2 fields"}, ""},
      {"CatalogNoMagnitudeColumn", "header.csv", "ra_deg,dec_deg\n10,20\n", kCatalog, {"header.csv: line 1", "header needs"},
       ""},
      {"CatalogNan", "nan.csv", "ra_deg,dec_deg,vmag\n10,20,nan\n", kCatalog, {"nan.csv: line 2", "not a number"}, ""},
      {"CatalogNoStars", "none.csv", "ra_deg,dec_deg,vmag\n", kCatalog, {"none.csv", "no stars"}, ""},
      {"CatalogBscUnterminatedName", "quote.bsc", "# c\n-16.7 6.75 -1.46 \"Sir\n", kCatalog,
       {"quote.bsc: line 2", "unterminated"}, ""},
      {"CatalogBscRaOutOfRange", "ra.bsc", "# c\n-16.7 25.0 -1.46 \"Sirius\"\n", kCatalog, {"ra.bsc: line 2", "25 h"}, ""},
      {"CatalogMissing", "", "", "starmap scan --catalog {dir}/none.csv --json", {"--catalog", "none.csv", "does not exist"}, ""},
      // --- scenario files (stray run) ---
      {"ScenarioUnknownKey", "s.toml", "[pst]\nrayz = 1000\n", kRun, {"s.toml:2", "unknown key 'pst.rayz'"}, "out"},
      {"ScenarioUnknownSection", "s.toml", "[pts]\nrays = 1000\n", kRun, {"s.toml:", "unknown key 'pts"}, "out"},
      {"ScenarioWrongType", "s.toml", "[pst]\nrays = \"many\"\n", kRun, {"s.toml:2", "pst.rays", "expected an integer"},
       "out"},
      {"ScenarioSyntax", "s.toml", "[pst\nrays = 3\n", kRun, {"s.toml:1", "expected ']'"}, "out"},
      {"ScenarioMissingGridFile", "s.toml", "[earth]\nreflectance = \"file\"\n", kRun,
       {"s.toml", "earth.grid_file", "required"}, "out"},
      {"ScenarioMissingMeshFile", "s.toml", "[baffle]\nmesh = \"none.obj\"\n[pst]\nexclusion_angle_deg = 30\n", kRun,
       {"none.obj", "no such file"}, "out"},
      {"ScenarioNegativeAltitude", "s.toml", "[orbit]\naltitude_km = -100.0\n", kRun,
       {"s.toml:2", "orbit.altitude_km", "out of range"}, "out"},
      {"ScenarioAltitudeInsideEarth", "s.toml", "[albedo]\naltitudes_km = \"-7000\"\n", kRun,
       {"s.toml:2", "albedo.altitudes_km", "must be positive"}, "out"},
      {"ScenarioAngleBeyond180", "s.toml", "[pst]\nangles_deg = \"0:200:10\"\n", kRun,
       {"s.toml:2", "pst.angles_deg", "outside 0..180"}, "out"},
      {"ScenarioElevationBeyond90", "s.toml", "[albedo]\nelevations_deg = \"20:120:10\"\n", kRun,
       {"s.toml:2", "albedo.elevations_deg", "outside -90..90"}, "out"},
      {"ScenarioZeroRays", "s.toml", "[pst]\nrays = 0\n", kRun, {"s.toml:2", "pst.rays", "out of range"}, "out"},
      {"ScenarioSlitWiderThanField", "s.toml", "[focal_plane]\nslit_width_deg = 10.0\n", kRun,
       {"s.toml:2", "focal_plane.slit_width_deg", "smaller than the slit spacing"}, "out"},
      {"ScenarioNan", "s.toml", "[optics]\nfocal_length_mm = nan\n", kRun, {"s.toml:2", "optics.focal_length_mm", "finite"},
       "out"},
      {"ScenarioBadChoice", "s.toml", "[pst]\nmethod = \"guess\"\n", kRun, {"s.toml:2", "pst.method", "not one of"}, "out"},
      {"ScenarioSetUnknownKey", "", "", "run --quick --set pst.rayz=3 --out {dir}/out", {"pst.rayz", "unknown"}, "out"},
      {"ScenarioMissing", "", "", "run {dir}/none.toml --quick --out {dir}/out", {"none.toml", "not found"}, "out"},
      // --- command-line flags ---
      {"FlagAnglesNan", "", "", kTubePst + "--angles 0:nan:5 --out {dir}/pst.csv", {"--angles", "non-finite"}, "pst.csv"},
      {"FlagAnglesBeyond180", "", "", kTubePst + "--angles 0:200:5 --out {dir}/pst.csv", {"--angles", "185"}, "pst.csv"},
      {"FlagAnglesZeroStep", "", "", kTubePst + "--angles 0:10:0 --out {dir}/pst.csv", {"--angles", "step must be positive"},
       "pst.csv"},
      {"FlagRaysNan", "", "", "pst --baffle {dir}/tube.obj --material '*=absorber' --angles 0 --rays nan --out {dir}/pst.csv", {"--rays", "nan"}, "pst.csv"},
      {"FlagRaysZero", "", "", "pst --baffle {dir}/tube.obj --material '*=absorber' --angles 0 --rays 0 --out {dir}/pst.csv", {"--rays", "not in range"}, "pst.csv"},
      {"FlagApertureNan", "", "", kTubePst + "--angles 0 --aperture-radius-mm nan --out {dir}/pst.csv",
       {"--aperture-radius-mm", "finite"}, "pst.csv"},
      {"FlagMaterialNan", "", "", "pst --baffle {dir}/tube.obj --material '*=lambertian:nan' --angles 0 --out {dir}/pst.csv",
       {"--material", "not a finite number"}, "pst.csv"},
      {"FlagMaterialOutOfRange", "", "", "pst --baffle {dir}/tube.obj --material '*=lambertian:2' --angles 0 --out {dir}/pst.csv",
       {"--material", "must be in [0, 1]"}, "pst.csv"},
      {"FlagUnits", "", "", kTubePst + "--angles 0 --units km --out {dir}/pst.csv", {"--units", "km"}, "pst.csv"},
      {"FlagUnknown", "", "", kTubePst + "--angles 0 --frobnicate --out {dir}/pst.csv", {"--frobnicate"}, "pst.csv"},
      {"FlagThreadsNegative", "", "", "--threads -3 " + kTubePst + "--angles 0 --out {dir}/pst.csv", {"--threads", "-3"},
       "pst.csv"},
      {"FlagSeedNegative", "", "", "--seed -1 " + kTubePst + "--angles 0 --out {dir}/pst.csv", {"--seed", "-1"}, "pst.csv"},
      {"FlagSlitWiderThanSpacing", "", "",
       kTubePst + "--angles 0 --receiver focal --mask nslit --slit-width-deg 50 --out {dir}/pst.csv",
       {"--slit-width-deg", "50", "below the slit spacing"}, "pst.csv"},
      {"FlagUniformNan", "", "", "albedo --uniform nan --altitude-km 500 --elevation-deg 20 --spectrum {dir}/spectrum.csv",
       {"--uniform", "nan"}, "spectrum.csv"},
      {"FlagElevationBeyond90", "", "", kAlbedo + "--altitude-km 500 --elevation-deg 95", {"--elevation-deg", "95"},
       "spectrum.csv"},
      {"FlagAltitudeNegative", "", "", kAlbedo + "--altitude-km -500 --elevation-deg 20", {"--altitude-km", "positive"},
       "spectrum.csv"},
      {"FlagAltitudeInfinite", "", "", kAlbedo + "--altitude-km inf --elevation-deg 20", {"--altitude-km", "non-finite"},
       "spectrum.csv"},
      {"FlagSatelliteInsideEarth", "", "",
       "albedo --uniform 0.3 --sat-km 6000,0,0 --sun-dir 1,0,0 --boresight=-1,0,0 --spectrum {dir}/spectrum.csv",
       {"--sat-km"}, "spectrum.csv"},
      {"FlagAltitudeRangeZeroStep", "", "", kAlbedo + "--altitude-km 500:600:0 --elevation-deg 20",
       {"--altitude-km", "step must be positive"}, "spectrum.csv"},
  };
}

class BadInputCli : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputCli, RefusedWithExitTwoNamedReasonAndNoOutput) {
  const BadInput& row = GetParam();
  const fs::path dir = stray::test::scratch_dir("stray_bad_input");
  {
    std::ofstream tube(dir / "tube.obj");
    tube << tube_obj();
  }
  if (!row.file.empty()) std::ofstream(dir / row.file, std::ios::binary) << row.content;
  const std::string args = stray::test::substitute(stray::test::substitute(row.args, "{in}", (dir / row.file).string()), "{dir}", dir.string());
  const CliRun r = stray::test::run_stray(args, dir);
  stray::test::expect_refused(r.code, r.out, r.err, args, row.message, dir, row.output);
  // No temporary either: the folder holds only the inputs.
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == "tube.obj" || name == row.file) << "left behind: " << name;
  }
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Table, BadInputCli, ::testing::ValuesIn(table()),
                         [](const ::testing::TestParamInfo<BadInput>& info) { return info.param.name; });

nlohmann::json pst_points(const CliRun& r) {
  auto j = nlohmann::json::parse(r.out);
  return j["points"];
}

// Two-sided surfaces: flipping the winding of every triangle flips the stored normal, which the
// tracer re-orients against each incoming ray, so the PST is the same: the direct part (no
// surface involved) bit-identical, the scattered part within the combined 3σ (assimp's vertex
// welding numbers the flipped file's vertices differently, so paths differ in the last bits).
TEST(AcceptedMesh, InvertedNormalsGiveTheIdenticalPst) {
  const fs::path dir = stray::test::scratch_dir("stray_bad_input");
  std::ofstream(dir / "tube.obj") << tube_obj();
  std::ofstream(dir / "flip.obj") << tube_obj(1.0, true);
  const std::string tail = " --material '*=lambertian:0.5' --angles 5:25:10 --rays 3000 --seed 3 --json";
  const CliRun a = stray::test::run_stray("pst --baffle " + (dir / "tube.obj").string() + tail);
  const CliRun b = stray::test::run_stray("pst --baffle " + (dir / "flip.obj").string() + tail);
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  const auto pa = pst_points(a), pb = pst_points(b);
  ASSERT_EQ(pa.size(), 3u);
  ASSERT_EQ(pb.size(), 3u);
  for (std::size_t i = 0; i < pa.size(); ++i) {
    EXPECT_EQ(pa[i]["direct"], pb[i]["direct"]);
    const double sigma = std::hypot(pa[i]["scattered_err"].get<double>(), pb[i]["scattered_err"].get<double>());
    EXPECT_NEAR(pa[i]["scattered"].get<double>(), pb[i]["scattered"].get<double>(), 3 * sigma);
    EXPECT_GT(pa[i]["scattered"].get<double>(), 5 * pa[i]["scattered_err"].get<double>());  // the walls do scatter
  }
  fs::remove_all(dir);
}

// Three fins sharing one edge (x = y = 0, 0 ≤ z ≤ 50 mm): a non-manifold edge, which the tracer
// handles like any other; `baffle inspect` reports it and the PST command accepts the mesh.
TEST(AcceptedMesh, NonManifoldEdgeIsReportedAndTraced) {
  const fs::path dir = stray::test::scratch_dir("stray_bad_input");
  {
    std::ofstream f(dir / "fins.obj");
    f << "o fins\nv 0 0 0\nv 0 0 50\n";
    for (int k = 0; k < 3; ++k) {
      const double a = 2.0943951023931953 * k;
      f << "v " << 10 * std::cos(a) << " " << 10 * std::sin(a) << " 0\nv " << 10 * std::cos(a) << " "
        << 10 * std::sin(a) << " 50\n";
    }
    for (int k = 0; k < 3; ++k) f << "f 1 " << 3 + 2 * k << " " << 4 + 2 * k << "\nf 1 " << 4 + 2 * k << " 2\n";
  }
  const CliRun inspect = stray::test::run_stray("baffle inspect " + (dir / "fins.obj").string() + " --json");
  ASSERT_EQ(inspect.code, 0) << inspect.err;
  const auto j = nlohmann::json::parse(inspect.out);
  EXPECT_EQ(j["nonmanifold_edges"], 1);
  const CliRun pst = stray::test::run_stray("pst --baffle " + (dir / "fins.obj").string() +
                                            " --material '*=lambertian:0.5' --angles 0:20:10 --rays 500 --json");
  ASSERT_EQ(pst.code, 0) << pst.err;
  for (const auto& p : pst_points(pst)) EXPECT_TRUE(std::isfinite(p["pst"].get<double>()));
  fs::remove_all(dir);
}

}  // namespace
