// The design report (study/design.h): design.json, design.md, the convergence and overlay figures,
// and the folder written at the end.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/output_file.h"
#include "geometry/mesh_io.h"
#include "plot/picture_files.h"
#include "plot/presets.h"
#include "stray/version.h"
#include "study/design.h"
#include "study/pst_output.h"

namespace stray::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string objective_label(const DesignResult& r) {
  const std::string& o = r.request.objective;
  if (o == "pst-exit") return fmt::format("exit PST at θ = {}°", r.at_deg);
  if (o == "pst-focal") return fmt::format("focal PST at θ = {}°", r.at_deg);
  if (o == "exit") return "worst Earth-albedo exit irradiance [W/m²]";
  if (o == "focal") return "worst Earth-albedo focal irradiance [W/m²]";
  return fmt::format("lowest elevation φ meeting {:g} W/m² at H = {} km [°]", r.requirement_w_m2, r.altitude_km);
}

std::string constraint_text(const DesignConstraint& c) {
  return fmt::format("{}{} ≤ {:g}{}", c.name, c.at_deg ? fmt::format("@{}°", *c.at_deg) : "", c.limit,
                     c.unit.empty() ? "" : " " + c.unit);
}

json evaluation_json(const DesignResult& r, const DesignEvaluation& e) {
  json values = json::object();
  for (std::size_t i = 0; i < r.variables.size(); ++i) values[r.variables[i].key] = e.values[i];
  json j = {{"index", e.index}, {"phase", e.phase}, {"seed", e.seed}, {"values", values}, {"valid", e.valid},
            {"seconds", e.seconds}};
  if (e.valid) {
    j["objective"] = e.objective.value;
    j["objective_err"] = e.objective.err;
    j["feasible"] = e.feasible;
    json cons = json::object();
    for (std::size_t k = 0; k < r.constraints.size(); ++k)
      cons[constraint_text(r.constraints[k])] = {{"value", e.constraint_values[k].value},
                                                  {"err", e.constraint_values[k].err}};
    j["constraints"] = cons;
  } else {
    j["objective"] = nullptr;
    j["objective_err"] = nullptr;
    j["feasible"] = false;
    j["reason"] = e.reason;
  }
  return j;
}

}  // namespace

json design_json(const DesignResult& r) {
  json vars = json::array();
  for (std::size_t i = 0; i < r.variables.size(); ++i) {
    const DesignVariable& v = r.variables[i];
    vars.push_back({{"key", v.key}, {"min", v.min}, {"max", v.max}, {"unit", v.unit}, {"integer", v.integer},
                    {"start", r.start_values[i] ? json(*r.start_values[i]) : json("auto")}});
  }
  json cons = json::array();
  for (const auto& c : r.constraints) cons.push_back({{"name", constraint_text(c)}, {"limit", c.limit}, {"unit", c.unit}});
  json evals = json::array();
  for (const auto& e : r.evaluations) evals.push_back(evaluation_json(r, e));
  json start = evaluation_json(r, r.start());
  start["confirm"] = {{"seed", r.confirm_seed}, {"objective", r.start_confirm.value}, {"objective_err", r.start_confirm.err}};
  json best = evaluation_json(r, r.best());
  best["confirm"] = {{"seed", r.confirm_seed}, {"objective", r.best_confirm.value}, {"objective_err", r.best_confirm.err}};
  best["length_mm"] = r.best_figures.length_mm;
  best["outer_radius_mm"] = r.best_figures.outer_radius_mm;
  best["wall_area_cm2"] = r.best_figures.wall_area_cm2;
  return {{"version", kVersion},
          {"scenario", r.request.scenario_label},
          {"seed", r.request.seed},
          {"objective", r.request.objective},
          {"objective_label", objective_label(r)},
          {"at_deg", r.at_deg},
          {"altitude_km", r.altitude_km},
          {"algorithm", r.request.algorithm},
          {"budget", r.request.evaluations},
          {"paths_per_curve", r.paths_per_curve},
          {"quick", r.request.quick},
          {"variables", vars},
          {"constraints", cons},
          {"termination", r.termination},
          {"any_feasible", r.any_feasible},
          {"start_in_space", r.start_in_space},
          {"evaluations", evals},
          {"start", start},
          {"best", best},
          {"improvement", {{"delta", r.improvement},
                           {"sigma", r.improvement_sigma},
                           {"beyond_3sigma", r.improved_beyond_3sigma}}}};
}

std::string design_markdown(const DesignResult& r) {
  std::string md = fmt::format("# Baffle design: {} by {}\n\n", objective_label(r), r.request.algorithm);
  std::vector<std::string> vars;
  for (const auto& v : r.variables)
    vars.push_back(fmt::format("{} ∈ [{:g}, {:g}]{}{}", v.key, v.min, v.max, v.unit.empty() ? "" : " " + v.unit,
                               v.integer ? " (whole, enumerated)" : ""));
  md += fmt::format("Scenario {}, seed {}, {} paths per curve{}. Free: {}.", r.request.scenario_label, r.request.seed,
                    r.paths_per_curve, r.request.quick ? " (quick)" : "", fmt::join(vars, "; "));
  if (!r.constraints.empty()) {
    std::vector<std::string> cons;
    for (const auto& c : r.constraints) cons.push_back(constraint_text(c));
    md += fmt::format(" Constraints: {}.", fmt::join(cons, ", "));
  }
  const auto searched = std::count_if(r.evaluations.begin(), r.evaluations.end(), [](const auto& e) { return e.phase == "search"; });
  md += fmt::format(" {} design(s) searched of a budget of {} (besides the start and the two confirmations); optimiser: {}.\n\n",
                    searched, r.request.evaluations, r.termination);
  auto values = [&](const DesignEvaluation& e) {
    std::vector<std::string> items;
    for (std::size_t i = 0; i < r.variables.size(); ++i) items.push_back(fmt::format("{} = {:.5g}", r.variables[i].key, e.values[i]));
    return fmt::format("{}", fmt::join(items, ", "));
  };
  md += fmt::format("- **Start**: {}: {:.4g} ± {:.2g}\n", values(r.start()), r.start().objective.value, r.start().objective.err);
  md += fmt::format("- **Best** (evaluation {}{}): {}: {:.4g} ± {:.2g}; mesh {:.1f} mm long, {:.2f} mm outer radius, "
                    "{:.0f} cm² of wall\n",
                    r.best().index, r.any_feasible ? "" : ", no design met every constraint", values(r.best()),
                    r.best().objective.value, r.best().objective.err, r.best_figures.length_mm,
                    r.best_figures.outer_radius_mm, r.best_figures.wall_area_cm2);
  md += fmt::format("- **Confirmed** with the independent seed {}: start {:.4g} ± {:.2g}, best {:.4g} ± {:.2g}; "
                    "Δ = {:.3g} ± {:.2g} ({:.1f}σ): {}\n\n",
                    r.confirm_seed, r.start_confirm.value, r.start_confirm.err, r.best_confirm.value, r.best_confirm.err,
                    r.improvement, r.improvement_sigma, r.improvement_sigma > 0 ? r.improvement / r.improvement_sigma : 0.0,
                    r.improved_beyond_3sigma ? "better than the start beyond 3σ" : "not better than the start beyond 3σ");
  md += "| # | phase |";
  for (const auto& v : r.variables) md += " " + v.key + " |";
  md += " objective | 1σ |";
  for (const auto& c : r.constraints) md += " " + constraint_text(c) + " |";
  md += " s | note |\n|---|---|";
  for (std::size_t k = 0; k < r.variables.size() + r.constraints.size() + 4; ++k) md += "---|";
  md += "\n";
  for (const auto& e : r.evaluations) {
    md += fmt::format("| {} | {} |", e.index, e.phase);
    for (double x : e.values) md += fmt::format(" {:.5g} |", x);
    if (e.valid) {
      md += fmt::format(" {:.4g} | {:.2g} |", e.objective.value, e.objective.err);
      for (const auto& c : e.constraint_values) md += fmt::format(" {:.4g} |", c.value);
      std::vector<std::string> note;
      if (!e.feasible) note.push_back("infeasible");
      if (&e == &r.best()) note.push_back("**best**");
      md += fmt::format(" {:.1f} | {} |\n", e.seconds, fmt::join(note, ", "));
    } else {
      md += " | |";
      for (std::size_t k = 0; k < r.constraints.size(); ++k) md += " |";
      md += fmt::format(" {:.1f} | refused: {} |\n", e.seconds, e.reason);
    }
  }
  return md;
}

plot::Figure design_convergence_figure(const DesignResult& r) {
  plot::Figure fig(fmt::format("Design convergence: {}", objective_label(r)));
  plot::Axes& ax = fig.axes();
  ax.x = {"evaluation"};
  const bool log_axis = r.request.objective != "elevation";
  ax.y = {objective_label(r), log_axis ? plot::AxisScale::log10 : plot::AxisScale::linear};
  std::vector<double> x, y, err, bx, by;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& e : r.evaluations) {
    if (e.phase == "confirm" || !e.valid) continue;
    x.push_back(e.index);
    y.push_back(e.objective.value);
    err.push_back(e.objective.err);
    if (e.feasible && (e.phase == "search" || r.start_in_space)) best = std::min(best, e.objective.value);
    if (std::isfinite(best)) {
      bx.push_back(e.index);
      by.push_back(best);
    }
  }
  plot::Series& s = ax.add_series("each evaluation (1σ)", x, y);
  s.err_low = err;
  s.marker = plot::Marker::circle;
  s.line = plot::LineStyle::none;
  plot::Series& b = ax.add_series("best feasible so far", bx, by);
  b.line = plot::LineStyle::solid;
  if (r.request.objective == "elevation") ax.add_hline(r.start().objective.value, "start");
  return fig;
}

plot::Figure design_overlay_figure(const DesignResult& r) {
  plot::PstPlot plot;
  plot.title = fmt::format("Baffle design: exit PST, start vs best ({})", objective_label(r));
  plot.exclusion_deg = r.exclusion_angle_deg;
  plot.curves.push_back(pst_plot_curve(r.start_figures.exit_curve, r.start_figures.azimuth_deg, "start", false,
                                       plot::LineStyle::dashed));
  plot.curves.push_back(pst_plot_curve(r.best_figures.exit_curve, r.best_figures.azimuth_deg,
                                       fmt::format("best (evaluation {})", r.best().index)));
  return plot::pst_figure(plot);
}

void write_design_outputs(const fs::path& dir, const DesignResult& r) {
  const json j = design_json(r);
  const std::string md = design_markdown(r);
  const plot::Figure convergence = design_convergence_figure(r), overlay = design_overlay_figure(r);
  const std::string scenario = fmt::format(
      "# The best design of `stray design` (evaluation {}, {}): the start scenario with the free variables at\n"
      "# their best values; run it with `stray run best_scenario.toml`. File paths are absolute.\n{}",
      r.best().index, objective_label(r), r.best_scenario.to_toml());
  replace_folder_atomically(dir, [&](const fs::path& tmp) {
    write_file_atomically(tmp / "design.json", [&](std::ostream& s) { s << j.dump(2) << "\n"; });
    write_file_atomically(tmp / "design.md", [&](std::ostream& s) { s << md; });
    write_file_atomically(tmp / "best_scenario.toml", [&](std::ostream& s) { s << scenario; });
    plot::write_figure_png(tmp / "convergence.png", convergence);
    plot::write_figure_png(tmp / "pst_overlay.png", overlay);
    commit_file_atomically(tmp / "best_baffle.obj",
                           [&](const std::string& t) { geometry::export_mesh(r.best_figures.mesh, t); });
  });
}

}  // namespace stray::study
