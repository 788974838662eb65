#pragma once
// Tallies of a PST estimate, shared by every estimator (forward, forward-analog, adjoint).
//
// A tally holds, over N independent paths, the sum and sum of squares of each path's score X_i
// (its contribution to the PST, already normalised so that PST = mean X_i), split into direct
// (order 0) and scattered, plus plain sums by scatter order and by the part of the last scatter,
// and an energy ledger (what happened to the injected power). Mean, 1σ standard error and relative
// error are computed in one place (finalize). Tallies of blocks of paths are merged with merge()
// in a fixed block order by the caller, so the result does not depend on the thread count.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace stray::raytrace {

// Fates of the injected power, in units of the path start weight (sums over paths).
struct EnergyLedger {
  double injected = 0.0;
  double absorbed = 0.0;   // lost in surfaces (1 − albedo per scatter, and absorbers)
  double escaped = 0.0;    // left the scene without reaching the aperture
  double received = 0.0;   // crossed the aperture disk (whether or not a mask transmits it)
  double truncated = 0.0;  // still travelling when the maximum order cut the path
  double roulette = 0.0;   // net weight added by Russian roulette (gains − losses; zero on average)
  void merge(const EnergyLedger& o);
  // injected − (absorbed + escaped + received + truncated − roulette): zero up to rounding.
  double imbalance() const { return injected - (absorbed + escaped + received + truncated - roulette); }
};

// The mechanism of a score on a focal receiver (docs/cli.md `by_mechanism`): direct (no event but
// refraction), baffle (scatter on mesh parts only, no reflection on an optical surface), optics
// scatter (at least one scatter on an optical surface or on the lens's own mechanical parts: its
// edges, mounts, stop and barrel), ghost (a Fresnel, total internal or detector reflection and no
// optics scatter).
enum class Mechanism { direct = 0, baffle = 1, optics_scatter = 2, ghost = 3 };
inline constexpr std::array<const char*, 4> kMechanismNames{"direct", "baffle", "optics_scatter", "ghost"};

// One path's scores, collected while it is traced and folded into a Tally when it ends.
struct PathScore {
  double direct = 0.0;
  double scattered = 0.0;
};

struct Tally {
  Tally() = default;
  Tally(int max_order, std::size_t part_count) : by_order(max_order + 1, 0.0), by_part(part_count, 0.0) {}

  std::uint64_t paths = 0;
  double sum = 0.0, sum_sq = 0.0;
  double direct_sum = 0.0, direct_sum_sq = 0.0;
  double scattered_sum = 0.0, scattered_sum_sq = 0.0;
  std::vector<double> by_order;  // Σ scores of paths' pieces with exactly k scatter events
  std::vector<double> by_part;   // Σ scattered scores by part of the last scatter
  std::array<double, 4> by_mechanism{};  // Σ scores by Mechanism
  EnergyLedger energy;

  void add_path(const PathScore& s);
  // n paths that scored nothing (the same sums as n add_path calls with zero scores).
  void add_empty_paths(std::uint64_t n) { paths += n; }
  void merge(const Tally& o);
  // An empty tally of the same shape (orders, parts).
  Tally zeroed() const { return Tally(static_cast<int>(by_order.size()) - 1, by_part.size()); }
};

// Mean, 1σ standard error of the mean, relative error of one estimate.
struct Estimate {
  double mean = 0.0;
  double std_error = 0.0;
  double rel_error() const { return mean != 0.0 ? std_error / mean : 0.0; }
};
Estimate estimate_from_sums(double sum, double sum_sq, std::uint64_t n);

// A finished PST point (per source direction).
struct PstPoint {
  double theta_deg = 0.0, psi_deg = 0.0;
  Estimate pst, direct, scattered;
  std::vector<double> by_order;                           // PST carried by exactly k scatter events
  std::vector<std::pair<std::string, double>> by_part;    // PST by part of the last scatter
  std::array<double, 4> by_mechanism{};                   // PST by Mechanism (sums to pst)
  double truncated_fraction = 0.0;  // fraction of the injected power still travelling at the order cut
  std::uint64_t paths = 0;
  EnergyLedger energy;
};

// Turn a tally of scores into a PstPoint; part_names label by_part.
PstPoint finalize(const Tally& tally, double theta_deg, double psi_deg, const std::vector<std::string>& part_names);

}  // namespace stray::raytrace
