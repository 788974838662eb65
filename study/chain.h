#pragma once
// `stray run`, the chain: baffle → PST curves (exit and focal receivers, with 1σ errors) → the
// albedo spectrum E_n(θ, ψ) of every (H, φ) case → exit and focal irradiance by convolution, and
// the Sun's share → the orbit sweep → detection verdicts → the headline numbers of the report.
// Pure computation: no file is written here (study/report.h writes).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "albedo/entrance_irradiance.h"
#include "albedo/orbit.h"
#include "albedo/pst_table.h"
#include "raytrace/pst_problem.h"
#include "raytrace/scene.h"
#include "raytrace/top_paths.h"
#include "study/focal_budget.h"
#include "study/run_setup.h"

namespace stray::study {

// One detection verdict, for either detector model.
struct Verdict {
  double focal_irradiance_w_m2 = 0;  // albedo + Sun at the focal plane (the detector's stray light)
  double stray_power_w = 0;          // PMT: through the slit's transmitting area; array: per pixel
  double snr = 0, threshold = 0, margin = 0, limiting_magnitude = 0;
  bool detected = false, hv_cut = false;
};

struct AlbedoCase {
  double altitude_km = 0, elevation_deg = 0;
  albedo::AlbedoResult albedo;  // with the spectrum
  albedo::PstConvolution exit, focal, sun_exit, sun_focal;
  bool sun_blocked = false;
  double sun_off_axis_deg = 0;
  bool meets_requirement = false;  // albedo exit irradiance ≤ requirement
  Verdict verdict;
};

// The lowest mounting elevation of the case grid at one altitude meeting the requirement (it and
// every higher grid elevation meet it); none when no grid elevation qualifies.
struct RequiredElevation {
  double altitude_km = 0;
  std::optional<double> elevation_deg;
  double exit_irradiance_w_m2 = 0;      // at that elevation (or at the highest grid elevation)
  double exit_irradiance_err_w_m2 = 0;
};

struct StageTime {
  std::string stage;
  double seconds = 0;
};

struct ChainResult {
  raytrace::PstCurve pst_exit, pst_focal;
  albedo::PstTable exit_table, focal_table;  // the same, for interpolation and convolution
  std::vector<std::string> part_names;
  std::size_t triangles = 0;
  std::vector<AlbedoCase> cases;
  std::vector<albedo::OrbitSample> orbit;
  std::vector<Verdict> orbit_verdicts;
  // Headline numbers.
  double pst_exit_at_exclusion = 0, pst_exit_at_exclusion_err = 0;
  double pst_focal_at_exclusion = 0, pst_focal_at_exclusion_err = 0;
  std::vector<RequiredElevation> required;
  std::size_t worst_orbit_index = 0;       // max focal stray (albedo max + Sun) over the orbit
  std::size_t worst_orbit_exit_index = 0;  // max exit stray (albedo max + Sun) over the orbit
  double worst_orbit_exit_w_m2 = 0, worst_orbit_focal_w_m2 = 0;
  double worst_orbit_exit_albedo_w_m2 = 0;
  bool detected_everywhere = false;
  double min_margin = 0;
  std::string min_margin_where;
  // The forward paths carrying the most light to the exit at the exclusion angle (`stray paths`,
  // raytrace/top_paths.h): kPathsTop of them, from the PST's path count (at most kPathsRays).
  raytrace::TopPaths paths_at_exclusion;
  FocalBreakdown worst_focal;    // the worst albedo case's focal stray light by mechanism
  CleanlinessLimit cleanliness;  // the particle level at which the design star is first missed
  std::vector<StageTime> timings;
};

inline constexpr std::size_t kPathsTop = 30;
inline constexpr std::uint64_t kPathsRays = 200'000;

// `stage(i, n, name)` is called as each stage starts (progress lines).
ChainResult run_chain(const RunSetup& setup, const std::function<void(int, int, const std::string&)>& stage);

Verdict detect(const RunSetup& setup, double focal_irradiance_w_m2);

// Pieces of the chain, shared with `stray sweep`.
raytrace::PstCurve trace_pst(const RunSetup& setup, const raytrace::Scene& scene, const raytrace::Receiver& receiver,
                             const std::string& label);
raytrace::PstCurve trace_pst(const RunSetup& setup, const raytrace::PstProblem& problem, const std::string& label);
// The focal curve: through the ideal lens on `scene`, or through the traced lens (focal_trace_problem).
raytrace::PstCurve trace_focal_pst(const RunSetup& setup, const raytrace::Scene& scene, const std::string& label);
albedo::PstTable to_pst_table(const raytrace::PstCurve& curve, const std::string& name);
// The entrance irradiance and spectrum of every (H, φ) case (independent of the baffle).
std::vector<AlbedoCase> albedo_spectra(const RunSetup& setup);
// Exit/focal/Sun irradiance of each case through the PST curves, and the requirement flag.
void convolve_cases(const RunSetup& setup, std::vector<AlbedoCase>& cases, const albedo::PstTable& exit,
                    const albedo::PstTable& focal);
std::vector<RequiredElevation> required_elevations(const RunSetup& setup, const std::vector<AlbedoCase>& cases);
// PST at (θ, ψ) with its propagated 1σ error.
std::pair<double, double> pst_at(const albedo::PstTable& curve, double theta_deg, double psi_deg);

}  // namespace stray::study
