// End-to-end runs of the traced lens on the built executable (docs/cli.md "stray pst" optics flags,
// [optics] model = "lens"):
//  - `stray pst --lens` through the Double Gauss (.zmx) writes the lens block (its EFL equal to
//    `stray optics inspect`'s to 1e-9) and, for every focal point, by_mechanism whose four values
//    sum to pst (to 1e-12 relative, they partition the same scores); at θ = 0 the direct part
//    dominates; forward and adjoint agree within 3σ at an angle where baffle light dominates;
//  - `stray optics inspect --scenario` of assets/scenarios/star_tracker_lens.toml reports the lens of
//    its lens_file at its wavelength (EFL equal to inspecting the file at that wavelength);
//  - `stray run` of that scenario (--quick) writes summary.json with the lens block, the report's
//    by-mechanism table and the lens-layout picture;
//  - `stray render --pst-map --lens` of a star at 1° through the achromat puts the brightest pixel
//    of the float TIFF at x = −EFL·tan 1° (the star's spot, within a pixel and the lens's distortion);
//  - bad input exits 2 naming the flag or key and leaves no file behind: --lens without --receiver
//    focal, a lens flag without a lens, a missing lens file, a bad --image-plane, a detector
//    reflectance ≥ 1, model = "lens" without lens_file, focal_length_mm beside model = "lens", lens
//    keys in an ideal-lens scenario.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli/cli_run.h"

namespace {
namespace fs = std::filesystem;
using stray::test::CliRun;

fs::path scratch() { return stray::test::scratch_dir("stray_lens_cli"); }
CliRun run(const fs::path& dir, const std::string& args) { return stray::test::run_stray(args, dir); }
using stray::test::q;
fs::path src(const std::string& rel) { return fs::path(STRAY_SOURCE_DIR) / rel; }
const fs::path kGauss = src("assets/lenses/double_gauss_US583336-2.zmx");
const fs::path kBaffle = src("assets/baffles/starmapper_default.obj");

using stray::test::files_in;

const fs::path kDoublet = src("tests/data/lenses/doublet_thorlabs_AC254-100-A.zmx");

// The default baffle's parts (tube, entrance_lip, vane_*) painted; the lens's parts take their default.
nlohmann::json pst_json(const fs::path& dir, const fs::path& lens, const std::string& extra) {
  const CliRun r = run(dir, "pst --baffle " + q(kBaffle) +
                                " --material 'tube=lambertian:0.04' --material 'entrance_lip=lambertian:0.04' "
                                "--material 'vane_*=lambertian:0.04' --receiver focal --lens " +
                                q(lens) + " --json " + extra);
  EXPECT_EQ(r.code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

TEST(LensCli, PstThroughTheDoubleGaussHasTheLensAndItsMechanisms) {
  const fs::path dir = scratch();
  const nlohmann::json inspect =
      nlohmann::json::parse(run(dir, "optics inspect " + q(kGauss) + " --wavelength-nm 550 --json").out);
  const nlohmann::json j = pst_json(dir, kGauss, "--aperture-radius-mm 6.3 --angles 0:20:10 --rays 20000");
  ASSERT_TRUE(j.contains("lens"));
  EXPECT_NEAR(j["lens"]["efl_mm"].get<double>(), inspect["efl_mm"].get<double>(), 1e-9);
  EXPECT_EQ(j["lens"]["wavelength_nm"].get<double>(), 550.0);
  EXPECT_EQ(j["lens"]["traced_surfaces"].size(), 11u);  // 10 refracting surfaces (two air surfaces skipped) + detector
  for (const auto& p : j["points"]) {
    const auto& m = p["by_mechanism"];
    const double sum = m["direct"].get<double>() + m["baffle"].get<double>() + m["optics_scatter"].get<double>() +
                       m["ghost"].get<double>();
    EXPECT_NEAR(sum, p["pst"].get<double>(), 1e-12 * std::max(1e-300, p["pst"].get<double>()));
  }
  const auto& on_axis = j["points"][0];
  EXPECT_GT(on_axis["by_mechanism"]["direct"].get<double>(), 0.5 * on_axis["pst"].get<double>());
  // The generated mechanics are parts with the default material.
  bool barrel = false;
  for (const auto& part : j["parts"])
    if (part["name"] == "barrel") barrel = part["material"] == "lambertian:0.05";
  EXPECT_TRUE(barrel);
}

TEST(LensCli, ForwardAndAdjointAgreeThroughTheLens) {
  const fs::path dir = scratch();
  // The achromat behind the default baffle at 10° (sunlight through the lens onto the barrel) and
  // 15° (baffle light): both estimators resolve it to ≲ 15 %.
  const nlohmann::json f = pst_json(dir, kDoublet, "--angles 10:15:5 --rays 300000 --method forward");
  const nlohmann::json a = pst_json(dir, kDoublet, "--angles 10:15:5 --rays 300000 --method adjoint");
  for (int i = 0; i < 2; ++i) {
    const double fp = f["points"][i]["pst"], fe = f["points"][i]["pst_err"];
    const double ap = a["points"][i]["pst"], ae = a["points"][i]["pst_err"];
    EXPECT_GT(fp, 0.0);
    EXPECT_LT(fe, 0.3 * fp);
    EXPECT_LT(ae, 0.3 * ap);
    EXPECT_NEAR(fp, ap, 3 * std::hypot(fe, ae)) << "theta " << f["points"][i]["theta_deg"];
  }
}

TEST(LensCli, ScenarioWithALensInspectsAndRuns) {
  const fs::path dir = scratch();
  const fs::path scenario = src("assets/scenarios/star_tracker_lens.toml");
  const CliRun ins = run(dir, "optics inspect --scenario " + q(scenario) + " --json");
  ASSERT_EQ(ins.code, 0) << ins.err;
  const nlohmann::json a = nlohmann::json::parse(ins.out);
  const nlohmann::json b =
      nlohmann::json::parse(run(dir, "optics inspect " + q(kGauss) + " --wavelength-nm 587.56 --json").out);
  EXPECT_EQ(a["efl_mm"].get<double>(), b["efl_mm"].get<double>());
  EXPECT_EQ(a["wavelength_nm"].get<double>(), 587.56);

  const CliRun r = run(dir, "run " + q(scenario) + " --quick --out out");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json summary = nlohmann::json::parse(stray::test::slurp(dir / "out" / "summary.json"));
  ASSERT_TRUE(summary.contains("lens"));
  EXPECT_NEAR(summary["lens"]["efl_mm"].get<double>(), b["efl_mm"].get<double>(), 1e-9);
  EXPECT_GT(summary["lens"]["spot_rms_um"].get<double>(), 0.0);
  EXPECT_TRUE(summary["pst_focal"]["points"][0].contains("by_mechanism"));
  const std::string report = stray::test::slurp(dir / "out" / "report.md");
  EXPECT_NE(report.find("by mechanism"), std::string::npos);
  EXPECT_NE(report.find("lens (traced)"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "out" / "lens_layout.png"));
}

TEST(LensCli, RenderedStarLandsAtEflTanTheta) {
  const fs::path dir = scratch();
  const CliRun r = run(dir, "render --pst-map --baffle " + q(kBaffle) + " --material '*=lambertian:0.04' --theta-deg 1 " +
                                "--lens " + q(kDoublet) + " --rays 100000 --size-mm 8 --pixels 400 --out star.png --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const cv::Mat map = cv::imread((dir / "star.tiff").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(map.type(), CV_32F);
  cv::Point peak;
  cv::minMaxLoc(map, nullptr, nullptr, nullptr, &peak);
  const double px_mm = 8.0 / 400, x_mm = -4.0 + (peak.x + 0.5) * px_mm, y_mm = 4.0 - (peak.y + 0.5) * px_mm;
  const double efl = nlohmann::json::parse(run(dir, "optics inspect " + q(kDoublet) + " --wavelength-nm 550 --json").out)["efl_mm"];
  EXPECT_NEAR(x_mm, -efl * std::tan(1.0 * M_PI / 180), 1.5 * px_mm);
  EXPECT_NEAR(y_mm, 0.0, 1.5 * px_mm);
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

TEST(LensCli, BadLensInputExitsTwoAndWritesNothing) {
  const fs::path dir = scratch();
  const std::string base = "pst --baffle " + q(kBaffle) + " --material '*=absorber' --angles 10 --rays 100 --out o.json ";
  const std::pair<std::string, std::string> cases[] = {
      {base + "--lens " + q(kGauss), "--lens"},                                               // exit receiver
      {base + "--receiver focal --wavelength-nm 600", "--wavelength-nm"},                      // no lens
      {base + "--receiver focal --lens nowhere.zmx", "nowhere.zmx"},
      {base + "--receiver focal --lens " + q(kGauss) + " --image-plane focus", "--image-plane"},
      {base + "--receiver focal --lens " + q(kGauss) + " --detector-reflectance 1", "--detector-reflectance"},
      {base + "--receiver focal --lens " + q(kGauss) + " --focal-length-mm 50", "--focal-length-mm"},
  };
  for (const auto& [args, needle] : cases) {
    const CliRun r = run(dir, args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << ": " << r.err;
  }
  const std::string lens = kGauss.string();
  write(dir / "no_file.toml", "[optics]\nmodel = \"lens\"\n");
  write(dir / "two_f.toml", "[optics]\nmodel = \"lens\"\nfocal_length_mm = 50.0\nlens_file = \"" + lens + "\"\n");
  write(dir / "ideal.toml", "[optics]\nlens_scatter = \"none\"\nwavelength_nm = 600.0\n");
  for (const auto& [file, key] : {std::pair{"no_file.toml", "optics.lens_file"}, std::pair{"two_f.toml", "optics.focal_length_mm"},
                                  std::pair{"ideal.toml", "optics.wavelength_nm"}}) {
    const CliRun r = run(dir, std::string("run ") + file + " --quick --out out_" + file);
    EXPECT_EQ(r.code, 2) << file;
    EXPECT_NE(r.err.find(key), std::string::npos) << file << ": " << r.err;
  }
  EXPECT_EQ(files_in(dir), (std::vector<std::string>{"ideal.toml", "no_file.toml", "two_f.toml"}));
}

}  // namespace
