// The design optimiser (study/design.h): the request checked, the start evaluated, NLopt runs over
// the continuous variables for every combination of the whole-number ones, the best confirmed.
#include "study/design.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <map>

#include <fmt/format.h>
#include <nlopt.hpp>

#include "core/error.h"
#include "core/interrupt.h"
#include "core/log.h"
#include "study/run_setup.h"

namespace stray::study {
namespace {

namespace fs = std::filesystem;

nlopt::algorithm nlopt_algorithm(const std::string& name) {
  if (name == "bobyqa") return nlopt::LN_BOBYQA;
  if (name == "cobyla") return nlopt::LN_COBYLA;
  if (name == "sbplx") return nlopt::LN_SBPLX;
  if (name == "neldermead") return nlopt::LN_NELDERMEAD;
  throw_input_error("--algorithm {}: unknown (bobyqa, cobyla, sbplx, neldermead)", name);
}

const char* nlopt_result_text(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stop value reached";
    case nlopt::FTOL_REACHED: return "objective tolerance reached";
    case nlopt::XTOL_REACHED: return "step below 1e-3 of every range";
    case nlopt::MAXEVAL_REACHED: return "evaluation budget spent";
    case nlopt::MAXTIME_REACHED: return "time limit reached";
    case nlopt::ROUNDOFF_LIMITED: return "round-off limited";
    case nlopt::FORCED_STOP: return "stopped";
    default: return "failed";
  }
}

bool positive_figure(const std::string& name) { return name != "elevation"; }

// What the optimiser sees of a figure: log10 of a positive figure, the value of the elevation.
double scaled(const std::string& name, double v) {
  return positive_figure(name) ? std::log10(std::max(v, 1e-300)) : v;
}

std::string values_text(const std::vector<DesignVariable>& vars, const std::vector<double>& x) {
  std::vector<std::string> items;
  for (std::size_t i = 0; i < vars.size(); ++i) items.push_back(fmt::format("{}={:.6g}", vars[i].key, x[i]));
  return fmt::format("{}", fmt::join(items, " "));
}

// Constraint j of a valid evaluation as the optimiser sees it, c ≤ 0: log10(value/limit) for a
// positive figure, value − limit for the elevation.
double scaled_constraint(const DesignResult& r, const DesignEvaluation& e, std::size_t j) {
  const DesignConstraint& c = r.constraints[j];
  const double v = e.constraint_values[j].value;
  return positive_figure(c.name) ? std::log10(std::max(v, 1e-300) / c.limit) : v - c.limit;
}

// The worst constraint violation of an evaluation (0 when feasible; +inf when refused).
double violation(const DesignResult& r, const DesignEvaluation& e) {
  if (!e.valid) return std::numeric_limits<double>::infinity();
  double worst = 0;
  for (std::size_t j = 0; j < r.constraints.size(); ++j) worst = std::max(worst, scaled_constraint(r, e, j));
  return worst;
}

// The ranking of designs: feasible ones by their objective, then the valid ones by their worst
// violation, then the refused ones.
bool better(const DesignResult& r, const DesignEvaluation& a, const DesignEvaluation& b) {
  if (a.feasible != b.feasible) return a.feasible;
  if (a.feasible) return a.objective.value < b.objective.value;
  return violation(r, a) < violation(r, b);
}

class Evaluator {
 public:
  Evaluator(DesignResult& r, const FigureNeeds& needs, std::vector<AlbedoCase> spectra)
      : r_(r), needs_(needs), spectra_(std::move(spectra)) {}

  // The evaluation at `values` (integers already whole) with `seed`, traced once per distinct
  // point; `scenario` (the start as given) instead of the variables written into the base.
  const DesignEvaluation& at(const std::vector<double>& values, const std::string& phase, std::uint64_t seed,
                             const Scenario* scenario = nullptr, DesignFigures* keep = nullptr) {
    const std::string key = memo_key(values, seed);
    // A given scenario (the start as the file gives it) is not the design of `values`: never memoised.
    if (auto it = memo_.find(key); it != memo_.end() && !keep && !scenario) return r_.evaluations[it->second];
    throw_if_stopped();  // Ctrl-C between evaluations (core/interrupt.h)
    DesignEvaluation e;
    e.index = static_cast<int>(r_.evaluations.size());
    e.phase = phase;
    e.values = values;
    e.seed = seed;
    log_info("design: [{}] {} {}{}", e.index, phase, values_text(r_.variables, values),
             seed == r_.request.seed ? "" : fmt::format(" (seed {})", seed));
    const Scenario s = scenario ? *scenario : apply_design(r_.request.base, r_.variables, values);
    DesignFigures f = evaluate_design_figures(s, r_.request.quick, seed, needs_, spectra_);
    e.valid = f.valid;
    e.reason = f.reason;
    e.seconds = f.seconds;
    if (f.valid) {
      e.objective = design_figure(f, r_.request.objective, r_.at_deg);
      e.feasible = true;
      for (const auto& c : r_.constraints) {
        e.constraint_values.push_back(design_figure(f, c.name, c.at_deg));
        e.feasible = e.feasible && e.constraint_values.back().value <= c.limit;
      }
      log_info("design:   {} = {:.4g} ± {:.2g}{} ({:.1f} s)", r_.request.objective, e.objective.value, e.objective.err,
               e.feasible ? "" : " (infeasible)", e.seconds);
    } else {
      log_info("design:   refused: {}", e.reason);
    }
    r_.evaluations.push_back(e);
    if (!scenario) memo_[key] = r_.evaluations.size() - 1;
    if (phase == "search" && (!best_ || better(r_, e, r_.evaluations[*best_]))) {
      best_ = r_.evaluations.size() - 1;
      best_figures_ = f;
    }
    if (keep) *keep = std::move(f);
    return r_.evaluations.back();
  }

  // The optimiser's view of an evaluation: the scaled objective, and the constraints as c ≤ 0.
  double objective(const DesignEvaluation& e) {
    if (!e.valid) return (std::isfinite(worst_) ? worst_ : 0.0) + 1.0;
    const double g = scaled(r_.request.objective, e.objective.value);
    worst_ = std::isfinite(worst_) ? std::max(worst_, g) : g;
    return g;
  }
  double constraint(const DesignEvaluation& e, std::size_t j) const { return e.valid ? scaled_constraint(r_, e, j) : 1.0; }
  // Let a given evaluation (the start) take part in the search's ranking.
  void consider(std::size_t index, const DesignFigures& f) {
    if (!best_ || better(r_, r_.evaluations[index], r_.evaluations[*best_])) {
      best_ = index;
      best_figures_ = f;
    }
  }
  void remember(const std::vector<double>& values, std::uint64_t seed, std::size_t index) {
    memo_[memo_key(values, seed)] = index;
  }
  bool has_best() const { return best_.has_value(); }
  std::size_t best() const { return *best_; }
  const DesignFigures& best_figures() const { return best_figures_; }

 private:
  static std::string memo_key(const std::vector<double>& values, std::uint64_t seed) {
    return fmt::format("{}:{}", seed, fmt::join(values, ","));
  }

  DesignResult& r_;
  FigureNeeds needs_;
  std::vector<AlbedoCase> spectra_;
  std::map<std::string, std::size_t> memo_;
  double worst_ = -std::numeric_limits<double>::infinity();
  std::optional<std::size_t> best_;
  DesignFigures best_figures_;
};

// One optimiser run over the continuous variables (whole-number ones fixed in `fixed`).
struct Run {
  Evaluator* eval;
  DesignResult* r;
  std::vector<std::size_t> cont;  // indices of the continuous variables
  std::vector<double> fixed;      // every variable's value; the continuous ones overwritten
  std::exception_ptr error;
  nlopt::opt* opt = nullptr;

  const DesignEvaluation& evaluate(const std::vector<double>& u) {
    std::vector<double> x = fixed;
    for (std::size_t k = 0; k < cont.size(); ++k) {
      const DesignVariable& v = r->variables[cont[k]];
      x[cont[k]] = v.min + std::clamp(u[k], 0.0, 1.0) * (v.max - v.min);
    }
    return eval->at(x, "search", r->request.seed);
  }
};

double objective_cb(const std::vector<double>& u, std::vector<double>&, void* data) {
  Run& run = *static_cast<Run*>(data);
  try {
    return run.eval->objective(run.evaluate(u));
  } catch (...) {
    run.error = std::current_exception();
    run.opt->force_stop();
    return 0.0;
  }
}

struct ConstraintData {
  Run* run;
  std::size_t j;
};

double constraint_cb(const std::vector<double>& u, std::vector<double>&, void* data) {
  auto& d = *static_cast<ConstraintData*>(data);
  try {
    return d.run->eval->constraint(d.run->evaluate(u), d.j);
  } catch (...) {
    d.run->error = std::current_exception();
    d.run->opt->force_stop();
    return 0.0;
  }
}

// Every combination of the whole-number variables (one empty combination when there are none).
std::vector<std::vector<double>> integer_combinations(const std::vector<DesignVariable>& vars) {
  std::vector<std::vector<double>> combos{{}};
  for (const auto& v : vars) {
    if (!v.integer) continue;
    std::vector<std::vector<double>> next;
    for (const auto& c : combos)
      for (double x = v.min; x <= v.max + 0.5; x += 1.0) {
        auto d = c;
        d.push_back(x);
        next.push_back(d);
      }
    combos = std::move(next);
  }
  return combos;
}

}  // namespace

DesignResult run_design(const DesignRequest& q) {
  DesignResult r;
  r.request = q;
  const Scenario& base = q.base;
  static const std::vector<std::string> objectives = {"pst-exit", "pst-focal", "exit", "focal", "elevation"};
  if (std::find(objectives.begin(), objectives.end(), q.objective) == objectives.end())
    throw_input_error("--objective {}: unknown (pst-exit, pst-focal, exit, focal, elevation)", q.objective);
  const nlopt::algorithm algorithm = nlopt_algorithm(q.algorithm);
  if (q.vary.empty()) throw_input_error("design: give at least one --vary KEY=MIN:MAX");
  if (q.evaluations < 1 || q.evaluations > 10000) throw_input_error("--evaluations {}: expected 1 to 10000", q.evaluations);
  for (const auto& v : q.vary) {
    r.variables.push_back(parse_design_variable(v, base));
    for (std::size_t i = 0; i + 1 < r.variables.size(); ++i)
      if (r.variables[i].key == r.variables.back().key) throw_input_error("--vary {}: given twice", r.variables.back().key);
  }
  for (const auto& c : q.constraints) r.constraints.push_back(parse_design_constraint(c));
  if (!q.out_dir.empty() && fs::exists(q.out_dir) && !fs::is_directory(q.out_dir))
    throw_input_error("--out {}: exists and is not a folder", q.out_dir.string());
  const auto combos = integer_combinations(r.variables);
  if (combos.size() > static_cast<std::size_t>(q.evaluations))
    throw_input_error("--evaluations {}: fewer than the {} combinations of the whole-number variables", q.evaluations,
                      combos.size());

  if (base.has("pst.target_rel_err"))
    throw_input_error("design: pst.target_rel_err ({}) would stop every design at its own path count and break the "
                      "common random numbers; set pst.rays instead", base.origin("pst.target_rel_err"));
  // The base set-up: the start design must stand, and it fixes the angle, altitude and cases.
  const RunSetup base_setup = setup_run(base, q.quick, q.seed);
  r.at_deg = q.at_deg.value_or(base_setup.exclusion_angle_deg);
  r.altitude_km = q.altitude_km.value_or(base_setup.altitudes_km.front());
  r.exclusion_angle_deg = base_setup.exclusion_angle_deg;
  r.requirement_w_m2 = base_setup.requirement_w_m2;
  r.paths_per_curve = base_setup.pst_options.paths_per_angle;
  FigureNeeds needs;
  needs.altitude_km = r.altitude_km;
  auto uses = [&](const std::string& name) {
    if (q.objective == name) return true;
    return std::any_of(r.constraints.begin(), r.constraints.end(), [&](const auto& c) { return c.name == name; });
  };
  needs.focal = uses("pst-focal") || uses("focal");
  needs.albedo = uses("exit") || uses("focal") || uses("elevation");
  if (uses("elevation")) {
    if (std::find(base_setup.altitudes_km.begin(), base_setup.altitudes_km.end(), r.altitude_km) ==
        base_setup.altitudes_km.end())
      throw_input_error("--altitude-km {}: not one of the scenario's albedo altitudes", r.altitude_km);
    if (base_setup.elevations_deg.size() < 2)
      throw_input_error("--objective elevation: albedo.elevations_deg needs at least two elevations to interpolate");
    if (!(base_setup.requirement_w_m2 > 0))
      throw_input_error("--objective elevation: albedo.requirement_w_m2 must be positive (every elevation meets 0 W/m² "
                        "only without light)");
  }
  const bool optics_var = std::any_of(r.variables.begin(), r.variables.end(),
                                      [](const auto& v) { return v.kind == DesignVariable::Kind::optics; });
  if (optics_var && !needs.focal)
    throw_input_error("--vary cl_level/roughness_nm: an optics key changes only the focal figures (objective or "
                      "constraint pst-focal or focal)");
  const auto& angles = base_setup.angles_deg;
  if (q.objective.rfind("pst-", 0) == 0 && (r.at_deg < angles.front() || r.at_deg > angles.back()))
    throw_input_error("--at-deg {}: outside the scenario's PST angles ({} to {} deg)", r.at_deg, angles.front(),
                      angles.back());
  for (const auto& c : r.constraints)
    if (c.at_deg && (*c.at_deg < angles.front() || *c.at_deg > angles.back()))
      throw_input_error("--constraint {}@{}: outside the scenario's PST angles ({} to {} deg)", c.name, *c.at_deg,
                        angles.front(), angles.back());
  std::vector<AlbedoCase> spectra;
  if (needs.albedo) {
    log_info("design: albedo spectra of {} case(s)", base_setup.altitudes_km.size() * base_setup.elevations_deg.size());
    spectra = albedo_spectra(base_setup);
  }
  Evaluator eval(r, needs, std::move(spectra));

  // The start: the scenario as given (an `auto` key left auto). When every variable has its
  // value inside the bounds, the same design is the optimiser's first point.
  const std::vector<DesignStart> starts = design_start(base, r.variables);
  std::vector<double> x0, start_values;
  bool start_inside = true;
  for (std::size_t i = 0; i < r.variables.size(); ++i) {
    const DesignVariable& v = r.variables[i];
    const std::optional<double>& s = starts[i].value;
    r.start_values.push_back(s);
    start_inside = start_inside && starts[i].exact && *s >= v.min && *s <= v.max;
    double x = std::clamp(s.value_or(0.5 * (v.min + v.max)), v.min, v.max);
    if (v.integer) x = std::round(x);
    x0.push_back(x);
    start_values.push_back(s.value_or(x));
  }
  eval.at(start_values, "start", q.seed, &base, &r.start_figures);
  if (!r.start().valid) throw_input_error("design: the start design is refused: {}", r.start().reason);
  eval.objective(r.start());  // the reference of the refused designs' penalty
  r.start_in_space = start_inside;
  if (start_inside) {  // the same design as the search's x0: traced once, and a candidate
    eval.remember(start_values, q.seed, 0);
    eval.consider(0, r.start_figures);
  }

  // The search: one optimiser run per combination of the whole-number variables.
  std::vector<std::size_t> cont;
  for (std::size_t i = 0; i < r.variables.size(); ++i)
    if (!r.variables[i].integer) cont.push_back(i);
  int budget = q.evaluations;
  std::vector<std::string> terminations;
  for (std::size_t c = 0; c < combos.size(); ++c) {
    const int share = budget / static_cast<int>(combos.size() - c);
    budget -= share;
    Run run{&eval, &r, cont, x0, nullptr, nullptr};
    for (std::size_t i = 0, k = 0; i < r.variables.size(); ++i)
      if (r.variables[i].integer) run.fixed[i] = combos[c][k++];
    if (cont.empty()) {  // nothing continuous: the combination is the design
      eval.at(run.fixed, "search", q.seed);
      continue;
    }
    const unsigned n = static_cast<unsigned>(cont.size());
    std::vector<double> u(n);
    for (unsigned k = 0; k < n; ++k) {
      const DesignVariable& v = r.variables[cont[k]];
      u[k] = (x0[cont[k]] - v.min) / (v.max - v.min);
    }
    const bool wrap = !r.constraints.empty() && algorithm != nlopt::LN_COBYLA;
    nlopt::opt local(algorithm, n);
    nlopt::opt opt = wrap ? nlopt::opt(nlopt::AUGLAG, n) : nlopt::opt(algorithm, n);
    for (nlopt::opt* o : {&opt, &local}) {
      o->set_lower_bounds(std::vector<double>(n, 0.0));
      o->set_upper_bounds(std::vector<double>(n, 1.0));
      o->set_xtol_abs(1e-3);
      o->set_initial_step(std::vector<double>(n, 0.25));
    }
    if (wrap) opt.set_local_optimizer(local);
    opt.set_maxeval(std::max(share, 1));
    run.opt = &opt;
    opt.set_min_objective(objective_cb, &run);
    std::vector<ConstraintData> cdata(r.constraints.size());
    for (std::size_t j = 0; j < r.constraints.size(); ++j) {
      cdata[j] = {&run, j};
      opt.add_inequality_constraint(constraint_cb, &cdata[j], 0.0);
    }
    double fmin = 0;
    nlopt::result result = nlopt::FAILURE;
    try {
      result = opt.optimize(u, fmin);
    } catch (const nlopt::roundoff_limited&) {
      result = nlopt::ROUNDOFF_LIMITED;
    } catch (const nlopt::forced_stop&) {
      result = nlopt::FORCED_STOP;
    } catch (const std::invalid_argument& e) {
      throw_input_error("--algorithm {}: NLopt refused the problem ({})", q.algorithm, e.what());
    } catch (const std::runtime_error&) {
      result = nlopt::FAILURE;
    }
    if (run.error) std::rethrow_exception(run.error);  // an interruption or an error of an evaluation
    std::string label = nlopt_result_text(result);
    if (combos.size() > 1) {
      std::vector<std::string> fixed;
      for (std::size_t i = 0; i < r.variables.size(); ++i)
        if (r.variables[i].integer) fixed.push_back(fmt::format("{}={}", r.variables[i].key, run.fixed[i]));
      label = fmt::format("{}: {}", fmt::join(fixed, " "), label);
    }
    terminations.push_back(label);
  }
  r.termination = terminations.empty() ? "every combination evaluated" : fmt::format("{}", fmt::join(terminations, "; "));
  // No valid design searched (every one refused): the start stands.
  if (eval.has_best() && r.evaluations[eval.best()].valid) {
    r.best_index = eval.best();
    r.best_figures = eval.best_figures();
  } else {
    r.best_index = 0;
    r.best_figures = r.start_figures;
  }
  r.any_feasible = std::any_of(r.evaluations.begin(), r.evaluations.end(),
                               [](const DesignEvaluation& e) { return e.feasible && e.phase != "confirm"; });
  r.best_scenario = apply_design(base, r.variables, r.best().values);
  if (r.best_index == 0) r.best_scenario = base;

  // The confirmation: the start and the best traced again with an independent seed.
  r.confirm_seed = q.seed + 1000003;
  const std::vector<double> start_at = r.start().values;
  r.start_confirm = eval.at(start_at, "confirm", r.confirm_seed, &base).objective;
  bool best_confirmed = true;
  if (r.best_index == 0) {
    r.best_confirm = r.start_confirm;
  } else {
    const std::vector<double> best_values = r.best().values;
    const DesignEvaluation& bc = eval.at(best_values, "confirm", r.confirm_seed);
    r.best_confirm = bc.objective;
    best_confirmed = bc.valid && bc.feasible;  // the constraints hold on the independent seed too
  }
  r.improvement = r.start_confirm.value - r.best_confirm.value;
  r.improvement_sigma = std::hypot(r.start_confirm.err, r.best_confirm.err);
  r.improved_beyond_3sigma =
      r.best_index != 0 && r.best().feasible && best_confirmed && r.improvement > 3 * r.improvement_sigma;
  return r;
}

}  // namespace stray::study
