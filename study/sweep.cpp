// The sweep (study/sweep.h): every variant set up, traced and ranked; the report texts.
#include "study/sweep.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <tuple>

#include <fmt/format.h>

#include "core/error.h"
#include "core/interrupt.h"
#include "core/log.h"
#include "core/output_file.h"
#include "geometry/baffle_builder.h"
#include "geometry/mesh_io.h"
#include "plot/picture_files.h"
#include "plot/presets.h"
#include "raytrace/scene.h"
#include "stray/version.h"
#include "study/chain.h"
#include "study/design_space.h"
#include "study/range_parse.h"
#include "study/pst_output.h"
#include "study/run_setup.h"

namespace stray::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A CSV cell: quoted (quotes doubled) when it holds a comma or a quote.
std::string csv_cell(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string figure_text(const SweepResult& r, const SweepVariant& v) {
  if (r.request.rank_by == "elevation" && !v.required_elevation_deg)
    return fmt::format("not met (E_exit {:.3g} W/m² at the highest elevation)", v.exit_at_top_w_m2);
  return fmt::format("{:.4g}", v.figure);
}

// The optics keys --vary takes besides the generator keys: the parameter of every term of that
// kind in optics.lens_scatter (the term appended when the model has none).
struct OpticsAxis {
  const char* key;
  const char* term;
};
constexpr OpticsAxis kOpticsAxes[] = {{"cl_level", "cl"}, {"roughness_nm", "roughness"}};

const OpticsAxis* optics_axis(const std::string& key) {
  for (const auto& a : kOpticsAxes)
    if (key == a.key) return &a;
  return nullptr;
}

}  // namespace

SweepResult run_sweep(const SweepRequest& q) {
  SweepResult r;
  r.request = q;
  const Scenario& base = q.base;
  const bool by_mesh = !q.meshes.empty();
  if (by_mesh && !q.vary.empty()) throw_input_error("--vary and --meshes are exclusive: vary generator keys or list mesh files");
  if (!by_mesh && q.vary.empty())
    throw_input_error("sweep: give --vary KEY=START:STOP:STEP (generator keys) or --meshes FILE [FILE ...]");
  std::vector<SweepAxis>& axes = r.axes;
  bool baffle_axis = false;
  for (const auto& v : q.vary) {
    const auto eq = v.find('=');
    if (eq == std::string::npos || eq == 0) throw_input_error("--vary '{}': expected KEY=START:STOP:STEP", v);
    SweepAxis a{v.substr(0, eq), parse_range(v.substr(eq + 1), "--vary " + v.substr(0, eq), 1000)};
    const auto& keys = geometry::baffle_keys();
    if (optics_axis(a.key)) {
      if (q.rank_by != "pst-focal" && q.rank_by != "focal")
        throw_input_error("--vary {}: an optics key changes only the focal figures; rank by pst-focal or focal (--rank)",
                          a.key);
      if (base.string("optics.model") == "lens")
        throw_input_error("--vary {}: varies the ideal lens's optics.lens_scatter; the scenario traces a lens", a.key);
    } else if (std::none_of(keys.begin(), keys.end(), [&](const auto& k) { return k.name == a.key; })) {
      throw_input_error("--vary {}: not a baffle generator key (see stray baffle generate --help) nor an optics key "
                        "(cl_level, roughness_nm: the parameter of optics.lens_scatter's cl or roughness terms)", a.key);
    } else {
      baffle_axis = true;
    }
    axes.push_back(std::move(a));
  }
  if (!by_mesh && baffle_axis && base.has("baffle.mesh"))
    throw_input_error("sweep: the scenario gives baffle.mesh; --vary regenerates the baffle (use --meshes FILE... to compare meshes)");
  std::size_t combos = by_mesh ? q.meshes.size() : 1;
  for (const auto& a : axes) combos *= a.values.size();
  if (combos > 500) throw_input_error("{}: {} variants (at most 500)", by_mesh ? "--meshes" : "--vary", combos);
  if (!q.out_dir.empty() && fs::exists(q.out_dir) && !fs::is_directory(q.out_dir))
    throw_input_error("--out {}: exists and is not a folder", q.out_dir.string());

  // The base setup fixes the albedo cases, the angle and the altitude of the figure.
  const RunSetup base_setup = setup_run(base, q.quick, q.seed);
  const double at_deg = r.at_deg = q.at_deg ? *q.at_deg : base_setup.exclusion_angle_deg;
  const double at_altitude = r.at_altitude_km = q.altitude_km ? *q.altitude_km : base_setup.altitudes_km.front();
  if (q.rank_by == "elevation" && std::find(base_setup.altitudes_km.begin(), base_setup.altitudes_km.end(), at_altitude) ==
                                   base_setup.altitudes_km.end())
    throw_input_error("--altitude-km {}: not one of the scenario's albedo altitudes", at_altitude);

  // --meshes: every file set up (imported, materials matched) before anything is traced.
  std::vector<std::optional<RunSetup>> prepared(combos);
  std::vector<SweepVariant>& variants = r.variants;
  variants.resize(combos);
  if (by_mesh) {
    for (std::size_t i = 0; i < combos; ++i) {
      const std::string& file = q.meshes[i];
      variants[i].mesh_file = file;
      Scenario s = base;
      s.set("baffle.mesh", json(fs::absolute(file).string()).dump());  // a TOML basic string
      s.set("baffle.set", "{}");
      if (!base.has("pst.exclusion_angle_deg"))  // the base scenario's (generator's) exclusion angle
        s.set("pst.exclusion_angle_deg", fmt::format("{}", base_setup.exclusion_angle_deg));
      try {
        prepared[i] = setup_run(s, q.quick, q.seed);
      } catch (const InputError& e) {
        throw_input_error("--meshes {}: {}", file, e.what());
      }
    }
  }
  const bool need_albedo = r.need_albedo = q.rank_by == "elevation" || q.rank_by == "focal";
  std::vector<AlbedoCase> spectra;
  if (need_albedo) {
    log_info("sweep: albedo spectra of {} case(s)", base_setup.altitudes_km.size() * base_setup.elevations_deg.size());
    spectra = albedo_spectra(base_setup);
  }
  for (std::size_t i = 0; i < combos; ++i) {
    throw_if_stopped();  // Ctrl-C between variants (core/interrupt.h)
    SweepVariant& v = variants[i];
    std::optional<RunSetup> setup;
    if (by_mesh) {
      log_info("sweep: [{}/{}] mesh {}", i + 1, combos, v.mesh_file);
      setup = std::move(prepared[i]);
    } else {
      std::size_t rest = i;
      Scenario s = base;
      auto table = s.table("baffle.set");
      std::string lens_scatter = s.string("optics.lens_scatter");
      for (auto it = axes.rbegin(); it != axes.rend(); ++it) {
        const double x = it->values[rest % it->values.size()];
        rest /= it->values.size();
        v.values.insert(v.values.begin(), x);
        if (const OpticsAxis* o = optics_axis(it->key)) lens_scatter = with_term_parameter(lens_scatter, o->term, x);
        else table[it->key] = fmt::format("{}", x);
      }
      s.set("baffle.set", toml_inline_table(table));
      if (lens_scatter != s.string("optics.lens_scatter")) s.set("optics.lens_scatter", json(lens_scatter).dump());
      std::vector<std::string> label;
      for (std::size_t k = 0; k < axes.size(); ++k) label.push_back(fmt::format("{}={}", axes[k].key, v.values[k]));
      log_info("sweep: [{}/{}] {}", i + 1, combos, fmt::join(label, " "));
      try {
        setup = setup_run(s, q.quick, q.seed);
      } catch (const InputError& e) {
        v.reason = e.what();
        log_info("sweep:   invalid: {}", v.reason);
        continue;
      }
    }
    v.valid = true;
    v.mesh = setup->mesh;
    const raytrace::Scene scene(setup->mesh);
    v.curve = trace_pst(*setup, scene, setup->exit_receiver, "pst exit");
    const albedo::PstTable exit = to_pst_table(v.curve, "exit");
    std::tie(v.pst_exit_at, v.pst_exit_at_err) = pst_at(exit, at_deg, setup->azimuths_deg.front());
    if (q.rank_by == "pst-focal" || q.rank_by == "focal") {
      const raytrace::PstCurve fc = trace_focal_pst(*setup, scene, "pst focal");
      const albedo::PstTable focal = to_pst_table(fc, "focal");
      if (q.rank_by == "pst-focal") v.figure = pst_at(focal, at_deg, setup->azimuths_deg.front()).first;
      if (need_albedo) {
        auto cases = spectra;
        convolve_cases(*setup, cases, exit, focal);
        for (const auto& c : cases) v.worst_focal_w_m2 = std::max(v.worst_focal_w_m2, c.focal.irradiance_w_m2);
        for (const auto& q : required_elevations(*setup, cases))
          if (q.altitude_km == at_altitude) v.required_elevation_deg = q.elevation_deg;
        if (q.rank_by == "focal") v.figure = v.worst_focal_w_m2;
      }
    } else if (q.rank_by == "elevation") {
      auto cases = spectra;
      convolve_cases(*setup, cases, exit, exit);
      for (const auto& q : required_elevations(*setup, cases))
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
  std::vector<std::size_t>& order = r.order;
  for (std::size_t i = 0; i < combos; ++i)
    if (variants[i].valid) order.push_back(i);
  if (order.empty()) throw_input_error("sweep: the builder refused every combination (first: {})", variants[0].reason);
  const bool by_elevation = q.rank_by == "elevation";
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) {
    const SweepVariant &x = variants[a], &y = variants[b];
    if (by_elevation && x.required_elevation_deg.has_value() != y.required_elevation_deg.has_value())
      return x.required_elevation_deg.has_value();
    return x.figure < y.figure;
  });
  for (std::size_t i = 0; i < combos; ++i)
    if (!variants[i].valid) order.push_back(i);

  r.paths_per_curve = base_setup.pst_options.paths_per_angle;
  r.quick = base_setup.quick;
  r.exclusion_angle_deg = base_setup.exclusion_angle_deg;
  r.azimuth_deg = base_setup.azimuths_deg.front();
  return r;
}

std::string sweep_csv(const SweepResult& r) {
  std::string csv = "rank,";
  if (r.by_mesh()) csv += "mesh,";
  for (const auto& a : r.axes) csv += a.key + ",";
  csv += fmt::format("valid,figure_{},pst_exit_at_{}_deg,exit_at_highest_elevation_w_m2,pst_exit_at_err,required_elevation_deg_at_{}_km,worst_focal_w_m2,reason\n",
                     r.request.rank_by, r.at_deg, r.at_altitude_km);
  int rank = 0;
  for (auto i : r.order) {
    const SweepVariant& v = r.variants[i];
    ++rank;
    std::string line = v.valid ? fmt::format("{},", rank) : std::string(",");
    if (r.by_mesh()) line += csv_cell(v.mesh_file) + ",";
    for (double x : v.values) line += fmt::format("{},", x);
    line += fmt::format("{},{:.9g},{:.9g},{:.9g},{:.4g},{},{:.9g},\"{}\"\n", v.valid ? 1 : 0, v.valid ? v.figure : 0.0,
                        v.pst_exit_at, v.exit_at_top_w_m2,
                        v.pst_exit_at_err, v.required_elevation_deg ? fmt::format("{}", *v.required_elevation_deg) : "",
                        v.worst_focal_w_m2, v.reason);
    csv += line;
  }
  return csv;
}

std::string sweep_markdown(const SweepResult& r) {
  const bool by_mesh = r.by_mesh();
  std::string md = fmt::format("# Baffle sweep: {} variant(s), ranked by {}\n\n", r.variants.size(), r.request.rank_by);
  md += fmt::format("Scenario {}, seed {}, {} paths per curve{}. PST at θ = {}°; required elevation at H = {} km.\n\n",
                    r.request.scenario_label, r.request.seed, r.paths_per_curve, r.quick ? " (quick)" : "", r.at_deg,
                    r.at_altitude_km);
  md += "| rank |";
  if (by_mesh) md += " mesh |";
  for (const auto& a : r.axes) md += " " + a.key + " |";
  md += " figure | PST exit at θ | required φ [°] | note |\n|---|";
  for (std::size_t k = 0; k < r.axes.size() + (by_mesh ? 1 : 0); ++k) md += "---|";
  md += "---|---|---|---|\n";
  int rank = 0;
  for (auto i : r.order) {
    const SweepVariant& v = r.variants[i];
    md += v.valid ? fmt::format("| {} |", ++rank) : std::string("| – |");
    if (by_mesh) md += fmt::format(" `{}` |", v.mesh_file);
    for (double x : v.values) md += fmt::format(" {} |", x);
    md += v.valid ? fmt::format(" {} | {:.3g} ± {:.2g} | {} | |\n", figure_text(r, v), v.pst_exit_at, v.pst_exit_at_err,
                                v.required_elevation_deg ? fmt::format("{}", *v.required_elevation_deg)
                                : r.need_albedo          ? std::string("not met")
                                                         : std::string("– (--rank elevation|focal)"))
                  : fmt::format(" | | | invalid: {} |\n", v.reason);
  }
  return md;
}

json sweep_summary(const SweepResult& r) {
  json jv = json::array();
  int rank = 0;
  for (auto i : r.order) {
    const SweepVariant& v = r.variants[i];
    ++rank;
    json j = {{"valid", v.valid}, {"values", v.values}};
    if (r.by_mesh()) j["mesh"] = v.mesh_file;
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
  json keys = json::array();
  for (const auto& a : r.axes) keys.push_back(a.key);
  json summary = {{"version", kVersion},   {"seed", r.request.seed},  {"rank_by", r.request.rank_by},
                  {"at_deg", r.at_deg},     {"altitude_km", r.at_altitude_km}, {"keys", keys},
                  {"best_values", r.best().values}, {"variants", jv}};
  if (r.by_mesh()) summary["best_mesh"] = r.best().mesh_file;
  return summary;
}

plot::Figure sweep_overlay_figure(const SweepResult& r) {
  plot::PstPlot plot;
  plot.title = fmt::format("Baffle sweep: exit PST of the variants (ranked by {})", r.request.rank_by);
  plot.exclusion_deg = r.exclusion_angle_deg;
  for (std::size_t k = 0; k < std::min<std::size_t>(r.order.size(), 8); ++k) {
    const SweepVariant& v = r.variants[r.order[k]];
    if (!v.valid) break;
    std::vector<std::string> label;
    if (r.by_mesh()) label.push_back(fs::path(v.mesh_file).filename().string());
    for (std::size_t a = 0; a < r.axes.size(); ++a) label.push_back(fmt::format("{}={}", r.axes[a].key, v.values[a]));
    plot.curves.push_back(pst_plot_curve(v.curve, r.azimuth_deg, fmt::format("#{} {}", k + 1, fmt::join(label, " "))));
  }
  return plot::pst_figure(plot);
}

void write_sweep_outputs(const fs::path& dir, const SweepResult& r) {
  const std::string csv = sweep_csv(r), md = sweep_markdown(r);
  const json summary = sweep_summary(r);
  const plot::Figure overlay = sweep_overlay_figure(r);
  replace_folder_atomically(dir, [&](const fs::path& tmp) {
    write_file_atomically(tmp / "sweep.csv", [&](std::ostream& s) { s << csv; });
    write_file_atomically(tmp / "sweep.md", [&](std::ostream& s) { s << md; });
    write_file_atomically(tmp / "summary.json", [&](std::ostream& s) { s << summary.dump(2) << "\n"; });
    plot::write_figure_png(tmp / "pst_overlay.png", overlay);
    commit_file_atomically(tmp / "best_baffle.obj", [&](const std::string& t) { geometry::export_mesh(r.best().mesh, t); });
  });
}

}  // namespace stray::study
