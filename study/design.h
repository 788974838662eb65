#pragma once
// Baffle design to a requirement (`stray design`): a derivative-free optimiser (NLopt: BOBYQA,
// COBYLA, Sbplx, Nelder–Mead) moves the free variables of study/design_space.h inside their
// bounds to minimise one figure of study/design_figures.h, under constraints NAME<=LIMIT.
//
// - Every evaluation regenerates the design and traces it with the scenario's estimator, path
//   count and seed: common random numbers, so the optimiser sees design differences, not noise.
// - The optimiser works on each continuous variable scaled to [0, 1] and on log10 of a positive
//   objective (PST, irradiance); the elevation objective in degrees.
// - Whole-number variables (vanes, segments) are enumerated: one optimiser run over the
//   continuous variables for every combination, the budget split evenly; never rounded.
// - A design the builder refuses (impossible geometry inside the bounds) is recorded with the
//   builder's reason and shown to the optimiser as one unit worse than the worst valid design so
//   far (a decade for a log objective, 1° for elevation), violating every constraint by one unit.
// - Constraints go to the optimiser as inequalities c ≤ 0 with c = log10(value/limit) (positive
//   figures) or value − limit (elevation). COBYLA takes them itself; BOBYQA, Sbplx and
//   Nelder–Mead run inside NLopt's augmented Lagrangian (AUGLAG) when constraints are given.
// - The best design is the feasible evaluation with the lowest objective. Picking the lowest of
//   many noisy values favours a lucky one, so the start and the best are traced once more with
//   an independent seed and the verdict "better than the start beyond 3σ" is taken on those:
//   Δ = f_start − f_best > 3 √(σ_start² + σ_best²) (conservative: the two share their draws).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "plot/figure.h"
#include "study/design_figures.h"
#include "study/design_space.h"
#include "study/scenario.h"

namespace stray::study {

struct DesignRequest {
  Scenario base;                      // --set overrides applied
  std::string scenario_label;         // the file, or "built-in default"
  std::vector<std::string> vary;      // KEY=MIN:MAX
  std::vector<std::string> constraints;  // NAME<=LIMIT
  std::string objective = "pst-exit";    // pst-exit | pst-focal | exit | focal | elevation
  std::optional<double> at_deg;       // pst objectives; default: the exclusion angle
  std::optional<double> altitude_km;  // elevation; default: the first albedo altitude
  std::string algorithm = "bobyqa";   // bobyqa | cobyla | sbplx | neldermead
  int evaluations = 40;               // the optimiser's budget (the start and the two confirmations come on top)
  bool quick = false;
  std::uint64_t seed = 1;
  std::filesystem::path out_dir;      // checked (not a file) before any tracing
};

struct DesignEvaluation {
  int index = 0;                 // 0 = the start
  std::string phase;             // "start", "search", "confirm"
  std::vector<double> values;    // as evaluated (whole numbers for integer variables)
  bool valid = false;
  std::string reason;
  Figure1s objective;
  std::vector<Figure1s> constraint_values;  // one per constraint
  bool feasible = false;         // valid and every constraint met
  double seconds = 0;
  std::uint64_t seed = 0;
};

struct DesignResult {
  DesignRequest request;
  std::vector<DesignVariable> variables;
  std::vector<DesignConstraint> constraints;
  std::vector<std::optional<double>> start_values;  // the scenario's own (none: left auto)
  bool start_in_space = false;  // the start is a point of the search (exact values inside the bounds)
  std::vector<DesignEvaluation> evaluations;        // start, search (in order), confirmations
  std::size_t best_index = 0;                       // into evaluations
  bool any_feasible = false;
  DesignFigures start_figures, best_figures;
  Scenario best_scenario;
  double at_deg = 0, altitude_km = 0, exclusion_angle_deg = 0, requirement_w_m2 = 0;
  std::uint64_t paths_per_curve = 0;
  std::string termination;  // NLopt's reason per optimiser run
  // The confirmation with an independent seed.
  std::uint64_t confirm_seed = 0;
  Figure1s start_confirm, best_confirm;
  double improvement = 0, improvement_sigma = 0;
  bool improved_beyond_3sigma = false;

  const DesignEvaluation& best() const { return evaluations[best_index]; }
  const DesignEvaluation& start() const { return evaluations.front(); }
};

// Throws InputError for a bad request (naming --vary, --constraint, --objective ...), and when
// the start design itself is refused.
DesignResult run_design(const DesignRequest& request);

nlohmann::json design_json(const DesignResult& result);
std::string design_markdown(const DesignResult& result);
plot::Figure design_convergence_figure(const DesignResult& result);
plot::Figure design_overlay_figure(const DesignResult& result);  // exit PST, start vs best

// DIR/design.json, design.md, convergence.png, pst_overlay.png, best_baffle.obj and
// best_scenario.toml, through DIR.tmp replacing DIR at the end; under MPI only rank 0 writes.
void write_design_outputs(const std::filesystem::path& dir, const DesignResult& result);

}  // namespace stray::study
