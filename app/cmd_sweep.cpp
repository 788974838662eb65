// stray sweep: baffle design evaluation (issue 8). Regenerates the baffle for every combination of
// `--vary KEY=A:B:STEP` (generator keys of baffle.set), or evaluates a list of mesh files
// (`--meshes FILE...`, each imported as the scenario's baffle.mesh with its baffle.units and
// materials), traces each PST curve with the scenario's estimator and ranks the variants by a
// figure of merit:
//   pst-exit / pst-focal  PST at --at-deg (default: the scenario's exclusion angle), lower is better
//   elevation             lowest mounting elevation of the albedo case grid meeting the exit
//                         requirement at --altitude-km (default: the first altitude), lower is better
//   focal                 worst Earth-albedo focal irradiance over the albedo cases, lower is better
// Writes DIR/sweep.csv, sweep.md (ranked table), pst_overlay.png, summary.json and the best
// variant's mesh DIR/best_baffle.obj, through DIR.tmp renamed at the end. A combination the builder
// refuses (impossible geometry) is listed as invalid with the builder's reason, not ranked; a mesh
// file that cannot be used (unreadable, a part no material rule matches) is an InputError naming
// the file, raised while every variant is set up, before any tracing or output.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/command_registry.h"
#include "core/log.h"
#include "core/output_file.h"
#include "plot/picture_files.h"
#include "study/range_parse.h"
#include "study/chain.h"
#include "study/run_setup.h"
#include "geometry/baffle_builder.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/work_share.h"
#include "geometry/mesh_io.h"
#include "plot/presets.h"
#include "stray/version.h"

namespace stray::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct SweepOptions {
  std::string scenario;
  std::vector<std::string> vary, sets, meshes;
  std::string rank = "pst-exit";
  double at_deg = -1;
  double altitude_km = -1;
  std::string out = "sweep";
  bool quick = false;
};

struct Axis {
  std::string key;
  std::vector<double> values;
};

struct Variant {
  std::vector<double> values;
  std::string mesh_file;  // --meshes: the variant's file
  bool valid = false;
  std::string reason;
  double figure = std::numeric_limits<double>::infinity();
  double pst_exit_at = 0, pst_exit_at_err = 0;
  std::optional<double> required_elevation_deg;
  double worst_focal_w_m2 = 0;
  double exit_at_top_w_m2 = 0;  // elevation figure: exit irradiance at the highest grid elevation
  raytrace::PstCurve curve;
  geometry::Mesh mesh;
};

std::string toml_table(const std::map<std::string, std::string>& t) {
  std::vector<std::string> items;
  for (const auto& [k, v] : t) {
    char* end = nullptr;
    std::strtod(v.c_str(), &end);
    const bool number = !v.empty() && end == v.c_str() + v.size();
    items.push_back(number ? fmt::format("{} = {}", k, v) : fmt::format("{} = \"{}\"", k, v));
  }
  return fmt::format("{{{}}}", fmt::join(items, ", "));
}

// A CSV cell: quoted (quotes doubled) when it holds a comma or a quote.
std::string csv_cell(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

void run_sweep(const SweepOptions& o, const GlobalOptions& global) {
  study::Scenario base = o.scenario.empty() ? study::Scenario::defaults() : study::Scenario::load(o.scenario);
  for (const auto& kv : o.sets) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw_input_error("--set '{}': expected KEY=VALUE", kv);
    base.set(kv.substr(0, eq), kv.substr(eq + 1));
  }
  const bool by_mesh = !o.meshes.empty();
  if (by_mesh && !o.vary.empty()) throw_input_error("--vary and --meshes are exclusive: vary generator keys or list mesh files");
  if (!by_mesh && o.vary.empty())
    throw_input_error("sweep: give --vary KEY=START:STOP:STEP (generator keys) or --meshes FILE [FILE ...]");
  if (!by_mesh && base.has("baffle.mesh"))
    throw_input_error("sweep: the scenario gives baffle.mesh; --vary regenerates the baffle (use --meshes FILE... to compare meshes)");
  std::vector<Axis> axes;
  for (const auto& v : o.vary) {
    const auto eq = v.find('=');
    if (eq == std::string::npos || eq == 0) throw_input_error("--vary '{}': expected KEY=START:STOP:STEP", v);
    Axis a{v.substr(0, eq), study::parse_range(v.substr(eq + 1), "--vary " + v.substr(0, eq), 1000)};
    const auto& keys = geometry::baffle_keys();
    if (std::none_of(keys.begin(), keys.end(), [&](const auto& k) { return k.name == a.key; }))
      throw_input_error("--vary {}: not a baffle generator key (see stray baffle generate --help)", a.key);
    axes.push_back(std::move(a));
  }
  std::size_t combos = by_mesh ? o.meshes.size() : 1;
  for (const auto& a : axes) combos *= a.values.size();
  if (combos > 500) throw_input_error("{}: {} variants (at most 500)", by_mesh ? "--meshes" : "--vary", combos);
  const fs::path dir = o.out;
  if (fs::exists(dir) && !fs::is_directory(dir)) throw_input_error("--out {}: exists and is not a folder", o.out);

  // The base setup fixes the albedo cases, the angle and the altitude of the figure.
  const study::RunSetup base_setup = study::setup_run(base, o.quick, global.seed);
  const double at_deg = o.at_deg >= 0 ? o.at_deg : base_setup.exclusion_angle_deg;
  const double at_altitude = o.altitude_km > 0 ? o.altitude_km : base_setup.altitudes_km.front();
  if (o.rank == "elevation" && std::find(base_setup.altitudes_km.begin(), base_setup.altitudes_km.end(), at_altitude) ==
                                   base_setup.altitudes_km.end())
    throw_input_error("--altitude-km {}: not one of the scenario's albedo altitudes", at_altitude);

  // --meshes: every file set up (imported, materials matched) before anything is traced.
  std::vector<std::optional<study::RunSetup>> prepared(combos);
  std::vector<Variant> variants(combos);
  if (by_mesh) {
    for (std::size_t i = 0; i < combos; ++i) {
      const std::string& file = o.meshes[i];
      variants[i].mesh_file = file;
      study::Scenario s = base;
      s.set("baffle.mesh", json(fs::absolute(file).string()).dump());  // a TOML basic string
      s.set("baffle.set", "{}");
      if (!base.has("pst.exclusion_angle_deg"))  // the base scenario's (generator's) exclusion angle
        s.set("pst.exclusion_angle_deg", fmt::format("{}", base_setup.exclusion_angle_deg));
      try {
        prepared[i] = study::setup_run(s, o.quick, global.seed);
      } catch (const InputError& e) {
        throw_input_error("--meshes {}: {}", file, e.what());
      }
    }
  }
  const bool need_albedo = o.rank == "elevation" || o.rank == "focal";
  std::vector<study::AlbedoCase> spectra;
  if (need_albedo) {
    log_info("sweep: albedo spectra of {} case(s)", base_setup.altitudes_km.size() * base_setup.elevations_deg.size());
    spectra = study::albedo_spectra(base_setup);
  }
  for (std::size_t i = 0; i < combos; ++i) {
    throw_if_stopped();  // Ctrl-C between variants (core/interrupt.h)
    Variant& v = variants[i];
    std::optional<study::RunSetup> setup;
    if (by_mesh) {
      log_info("sweep: [{}/{}] mesh {}", i + 1, combos, v.mesh_file);
      setup = std::move(prepared[i]);
    } else {
      std::size_t rest = i;
      study::Scenario s = base;
      auto table = s.table("baffle.set");
      for (auto it = axes.rbegin(); it != axes.rend(); ++it) {
        const double x = it->values[rest % it->values.size()];
        rest /= it->values.size();
        v.values.insert(v.values.begin(), x);
        table[it->key] = fmt::format("{}", x);
      }
      s.set("baffle.set", toml_table(table));
      std::vector<std::string> label;
      for (std::size_t k = 0; k < axes.size(); ++k) label.push_back(fmt::format("{}={}", axes[k].key, v.values[k]));
      log_info("sweep: [{}/{}] {}", i + 1, combos, fmt::join(label, " "));
      try {
        setup = study::setup_run(s, o.quick, global.seed);
      } catch (const InputError& e) {
        v.reason = e.what();
        log_info("sweep:   invalid: {}", v.reason);
        continue;
      }
    }
    v.valid = true;
    v.mesh = setup->mesh;
    const raytrace::Scene scene(setup->mesh);
    v.curve = study::trace_pst(*setup, scene, setup->exit_receiver, "pst exit");
    const albedo::PstTable exit = study::to_pst_table(v.curve, "exit");
    std::tie(v.pst_exit_at, v.pst_exit_at_err) = study::pst_at(exit, at_deg, setup->azimuths_deg.front());
    if (o.rank == "pst-focal" || o.rank == "focal") {
      const raytrace::PstCurve fc = study::trace_pst(*setup, scene, setup->focal_receiver, "pst focal");
      const albedo::PstTable focal = study::to_pst_table(fc, "focal");
      if (o.rank == "pst-focal") v.figure = study::pst_at(focal, at_deg, setup->azimuths_deg.front()).first;
      if (need_albedo) {
        auto cases = spectra;
        study::convolve_cases(*setup, cases, exit, focal);
        for (const auto& c : cases) v.worst_focal_w_m2 = std::max(v.worst_focal_w_m2, c.focal.irradiance_w_m2);
        for (const auto& q : study::required_elevations(*setup, cases))
          if (q.altitude_km == at_altitude) v.required_elevation_deg = q.elevation_deg;
        if (o.rank == "focal") v.figure = v.worst_focal_w_m2;
      }
    } else if (o.rank == "elevation") {
      auto cases = spectra;
      study::convolve_cases(*setup, cases, exit, exit);
      for (const auto& q : study::required_elevations(*setup, cases))
        if (q.altitude_km == at_altitude) {
          v.required_elevation_deg = q.elevation_deg;
          v.exit_at_top_w_m2 = q.exit_irradiance_w_m2;
          // Not met anywhere in the grid: ranked after every variant that meets it, by the exit
          // irradiance at the highest grid elevation.
          v.figure = q.elevation_deg ? *q.elevation_deg : q.exit_irradiance_w_m2;
        }
    } else {
      v.figure = v.pst_exit_at;
    }
  }
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < combos; ++i)
    if (variants[i].valid) order.push_back(i);
  if (order.empty()) throw_input_error("sweep: the builder refused every combination (first: {})", variants[0].reason);
  const bool by_elevation = o.rank == "elevation";
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) {
    const Variant &x = variants[a], &y = variants[b];
    if (by_elevation && x.required_elevation_deg.has_value() != y.required_elevation_deg.has_value())
      return x.required_elevation_deg.has_value();
    return x.figure < y.figure;
  });
  auto figure_text = [&](const Variant& v) {
    if (by_elevation && !v.required_elevation_deg)
      return fmt::format("not met (E_exit {:.3g} W/m² at the highest elevation)", v.exit_at_top_w_m2);
    return fmt::format("{:.4g}", v.figure);
  };
  for (std::size_t i = 0; i < combos; ++i)
    if (!variants[i].valid) order.push_back(i);

  // Outputs.
  std::string csv = "rank,";
  if (by_mesh) csv += "mesh,";
  for (const auto& a : axes) csv += a.key + ",";
  csv += fmt::format("valid,figure_{},pst_exit_at_{}_deg,exit_at_highest_elevation_w_m2,pst_exit_at_err,required_elevation_deg_at_{}_km,worst_focal_w_m2,reason\n",
                     o.rank, at_deg, at_altitude);
  std::vector<std::vector<std::string>> rows;
  json jv = json::array();
  int rank = 0;
  for (auto i : order) {
    const Variant& v = variants[i];
    ++rank;
    std::string line = v.valid ? fmt::format("{},", rank) : std::string(",");
    if (by_mesh) line += csv_cell(v.mesh_file) + ",";
    for (double x : v.values) line += fmt::format("{},", x);
    line += fmt::format("{},{:.9g},{:.9g},{:.9g},{:.4g},{},{:.9g},\"{}\"\n", v.valid ? 1 : 0, v.valid ? v.figure : 0.0,
                        v.pst_exit_at, v.exit_at_top_w_m2,
                        v.pst_exit_at_err, v.required_elevation_deg ? fmt::format("{}", *v.required_elevation_deg) : "",
                        v.worst_focal_w_m2, v.reason);
    csv += line;
    json j = {{"valid", v.valid}, {"values", v.values}};
    if (by_mesh) j["mesh"] = v.mesh_file;
    if (v.valid) {
      j["rank"] = rank;
      j["figure"] = v.figure;
      j["pst_exit_at"] = v.pst_exit_at;
      j["pst_exit_at_err"] = v.pst_exit_at_err;
      j["required_elevation_deg"] = v.required_elevation_deg ? json(*v.required_elevation_deg) : json(nullptr);
    } else {
      j["reason"] = v.reason;
    }
    jv.push_back(j);
  }
  std::string md = fmt::format("# Baffle sweep: {} variant(s), ranked by {}\n\n", combos, o.rank);
  md += fmt::format("Scenario {}, seed {}, {} paths per curve{}. PST at θ = {}°; required elevation at H = {} km.\n\n",
                    o.scenario.empty() ? "built-in default" : o.scenario, global.seed,
                    base_setup.pst_options.paths_per_angle, base_setup.quick ? " (quick)" : "", at_deg, at_altitude);
  md += "| rank |";
  if (by_mesh) md += " mesh |";
  for (const auto& a : axes) md += " " + a.key + " |";
  md += " figure | PST exit at θ | required φ [°] | note |\n|---|";
  for (std::size_t k = 0; k < axes.size() + (by_mesh ? 1 : 0); ++k) md += "---|";
  md += "---|---|---|---|\n";
  rank = 0;
  for (auto i : order) {
    const Variant& v = variants[i];
    md += v.valid ? fmt::format("| {} |", ++rank) : std::string("| – |");
    if (by_mesh) md += fmt::format(" `{}` |", v.mesh_file);
    for (double x : v.values) md += fmt::format(" {} |", x);
    md += v.valid ? fmt::format(" {} | {:.3g} ± {:.2g} | {} | |\n", figure_text(v), v.pst_exit_at, v.pst_exit_at_err,
                                v.required_elevation_deg ? fmt::format("{}", *v.required_elevation_deg)
                                : need_albedo            ? std::string("not met")
                                                         : std::string("– (--rank elevation|focal)"))
                  : fmt::format(" | | | invalid: {} |\n", v.reason);
  }
  const Variant& best = variants[order.front()];
  plot::PstPlot plot;
  plot.title = fmt::format("Baffle sweep: exit PST of the variants (ranked by {})", o.rank);
  plot.exclusion_deg = base_setup.exclusion_angle_deg;
  for (std::size_t r = 0; r < std::min<std::size_t>(order.size(), 8); ++r) {
    const Variant& v = variants[order[r]];
    if (!v.valid) break;
    plot::PstPlotCurve c;
    std::vector<std::string> label;
    if (by_mesh) label.push_back(fs::path(v.mesh_file).filename().string());
    for (std::size_t k = 0; k < axes.size(); ++k) label.push_back(fmt::format("{}={}", axes[k].key, v.values[k]));
    c.label = fmt::format("#{} {}", r + 1, fmt::join(label, " "));
    for (const auto& p : v.curve.points)
      if (p.psi_deg == base_setup.azimuths_deg.front()) {
        c.theta_deg.push_back(p.theta_deg);
        c.pst.push_back(p.pst.mean);
        c.pst_err.push_back(p.pst.std_error);
      }
    c.marker = plot::Marker::none;
    plot.curves.push_back(c);
  }
  json summary = {{"version", kVersion}, {"seed", global.seed}, {"rank_by", o.rank}, {"at_deg", at_deg},
                        {"altitude_km", at_altitude}, {"keys", [&] { json k = json::array(); for (auto& a : axes) k.push_back(a.key); return k; }()},
                        {"best_values", best.values}, {"variants", jv}};
  if (by_mesh) summary["best_mesh"] = best.mesh_file;

  if (!work_share().writes_outputs()) return;  // under MPI only rank 0 writes DIR (core/output_file.h)
  const fs::path tmp = fs::path(dir.string() + ".tmp");
  std::error_code ec;
  fs::remove_all(tmp, ec);
  try {
    fs::create_directories(tmp);
    write_file_atomically(tmp / "sweep.csv", [&](std::ostream& s) { s << csv; });
    write_file_atomically(tmp / "sweep.md", [&](std::ostream& s) { s << md; });
    write_file_atomically(tmp / "summary.json", [&](std::ostream& s) { s << summary.dump(2) << "\n"; });
    plot::write_figure_png(tmp / "pst_overlay.png", plot::pst_figure(plot));
    commit_file_atomically(tmp / "best_baffle.obj", [&](const std::string& t) { geometry::export_mesh(best.mesh, t); });
    const fs::path old = fs::path(dir.string() + ".old");
    fs::remove_all(old, ec);
    if (fs::exists(dir)) fs::rename(dir, old);
    fs::rename(tmp, dir);
    fs::remove_all(old, ec);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  fmt::print("{}", md);
  log_info("sweep: wrote {}/sweep.md, sweep.csv, pst_overlay.png, best_baffle.obj", dir.string());
}

void add_sweep_command(CLI::App& parent, const GlobalOptions& global) {
  auto* cmd = parent.add_subcommand(
      "sweep",
      "Baffle design sweep: regenerate the baffle for every combination of --vary KEY=A:B:STEP (generator keys),\n"
      "or evaluate a list of mesh files (--meshes FILE [FILE ...], each imported as the scenario's baffle.mesh with\n"
      "its baffle.units and materials; the exclusion angle is the scenario's pst.exclusion_angle_deg or its generated\n"
      "baffle's), trace each PST curve and rank the variants; writes sweep.md/csv, pst_overlay.png and best_baffle.obj\n"
      "in DIR. --vary and --meshes are exclusive; give the SCENARIO before --meshes (it takes every following word).");
  auto o = std::make_shared<SweepOptions>();
  cmd->add_option("scenario", o->scenario, "Scenario file (default: the built-in default scenario)");
  auto* vary = cmd->add_option("--vary", o->vary, "KEY=START:STOP:STEP over a baffle generator key, repeatable");
  cmd->add_option("--meshes", o->meshes,
                  "Mesh files to compare (any format assimp reads), one variant each; a file that cannot be used exits 2")
      ->excludes(vary);
  cmd->add_option("--rank", o->rank, "Figure of merit: pst-exit, pst-focal, elevation, focal (all: lower is better)")
      ->check(CLI::IsMember({"pst-exit", "pst-focal", "elevation", "focal"}))
      ->capture_default_str();
  cmd->add_option("--at-deg", o->at_deg, "Off-axis angle of the PST figures (default: the exclusion angle)")
      ->check(CLI::Range(0.0, 180.0));
  cmd->add_option("--altitude-km", o->altitude_km, "Altitude of the elevation figure (default: the first albedo altitude)");
  cmd->add_option("--set", o->sets, "Override one scenario key, KEY=TOML_VALUE, repeatable");
  cmd->add_option("--out", o->out, "Output folder")->capture_default_str();
  cmd->add_flag("--quick", o->quick, "Few paths and coarse grids (smoke test)");
  cmd->callback([o, &global] { run_sweep(*o, global); });
}

const CommandRegistration reg{"sweep", 85, &add_sweep_command};

}  // namespace
}  // namespace stray::app
