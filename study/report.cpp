#include "study/report.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include "core/output_file.h"
#include "core/units.h"
#include "study/focal_budget.h"
#include "study/lens_setup.h"
#include "study/lens_summary.h"
#include "study/pst_output.h"
#include "study/report_document.h"

namespace stray::study {
namespace {

using nlohmann::json;

std::string g3(double v) { return fmt::format("{:.3g}", v); }
std::string pm(double v, double e) { return fmt::format("{:.3g} ± {:.2g}", v, e); }

std::string yes_no(bool b) { return b ? "yes" : "no"; }

std::string required_text(const RequiredElevation& q, const RunSetup& s) {
  if (q.elevation_deg)
    return fmt::format("φ = {}° (E_exit = {} W/m²)", *q.elevation_deg, pm(q.exit_irradiance_w_m2, q.exit_irradiance_err_w_m2));
  return fmt::format("not met for φ ≤ {}° (E_exit = {} W/m² at φ = {}°)", s.elevations_deg.back(),
                     pm(q.exit_irradiance_w_m2, q.exit_irradiance_err_w_m2), s.elevations_deg.back());
}

std::string png_bytes(const cv::Mat& image) {
  std::vector<unsigned char> buf;
  cv::imencode(".png", image, buf);
  return std::string(buf.begin(), buf.end());
}

std::string focal_breakdown_text(const FocalBreakdown& b) {
  std::vector<std::string> terms;
  for (const auto& t : b.by_term)
    terms.push_back(t.surfaces > 1 || b.lens_terms_w_m2.size() > b.by_term.size()
                        ? fmt::format("{} on {} surface{} {}", t.term, t.surfaces, t.surfaces > 1 ? "s" : "", g3(t.w_m2))
                        : fmt::format("{} {}", t.term, g3(t.w_m2)));
  const auto& m = b.by_mechanism_w_m2;
  return fmt::format("{} W/m²: lens scatter of direct and baffle light {}{}, baffle light alone {}, ghosts {}, direct {}",
                     pm(b.total_w_m2, b.total_err_w_m2), g3(m[2]),
                     terms.empty() ? "" : fmt::format(" ({})", fmt::join(terms, ", ")), g3(m[1]), g3(m[3]), g3(m[0]));
}

std::string cleanliness_text(const CleanlinessLimit& c) {
  if (!c.computed) return fmt::format("not computed: {}", c.reason);
  std::vector<std::string> now;
  for (double l : c.levels_now) now.push_back(fmt::format("{:g}", l));
  const std::string scenario = fmt::format("the scenario's level: {}", fmt::join(now, ", "));
  if (c.fails_at_every_level)
    return fmt::format("missed already at level 1 (at {}): the stray light without particles is too much; {}", c.where, scenario);
  if (!c.failing_level)
    return fmt::format("detected up to level 1000, the standard's top level (smallest margin there {}); {}",
                       g3(c.margin_at_limit), scenario);
  return fmt::format("level {:.0f} (first missed at {}; bisection over the traced light, {} evaluations); {}",
                     *c.failing_level, c.where, c.evaluations, scenario);
}

Document build_document(const RunSetup& s, const ChainResult& r, const std::vector<RunFigure>& figures,
                        const RunMeta& meta) {
  Document d;
  const double req = s.requirement_w_m2;
  const std::string star = fmt::format("m = {:g}", s.detector == "pmt" ? s.pmt.star_magnitude : s.array.star_magnitude);
  d.title(fmt::format("Stray-light report: {}", meta.scenario_file));
  d.paragraph(fmt::format("stray {} (git {}), seed {}{}. Every number below was computed by this run.", meta.version,
                          meta.git_revision, meta.seed, s.quick ? ", QUICK smoke run (few paths, coarse grids)" : ""));
  d.heading("Answers");
  std::vector<std::vector<std::string>> t = {{"question", "answer"}};
  t.push_back({fmt::format("PST at the exclusion angle θ = {}°", s.exclusion_angle_deg),
               fmt::format("exit {}; focal {}", pm(r.pst_exit_at_exclusion, r.pst_exit_at_exclusion_err),
                           pm(r.pst_focal_at_exclusion, r.pst_focal_at_exclusion_err))});
  for (const auto& q : r.required)
    t.push_back({fmt::format("Lowest mounting elevation meeting {:g} W/m² at the exit, H = {} km", req, q.altitude_km),
                 required_text(q, s)});
  const auto& w = r.orbit[r.worst_orbit_index];
  const auto& we = r.orbit[r.worst_orbit_exit_index];
  t.push_back({fmt::format("Worst stray irradiance over the {} km orbit", s.orbit.orbit.altitude_m / 1e3),
               fmt::format("exit {} W/m² (albedo {} W/m² + Sun {} W/m²) at t = {:.1f} min; focal {} W/m² at t = {:.1f} min",
                           g3(r.worst_orbit_exit_w_m2), g3(we.exit_max_w_m2), g3(we.sun_exit_w_m2), we.time_s / 60,
                           g3(r.worst_orbit_focal_w_m2), w.time_s / 60)});
  std::size_t det_cases = 0, det_orbit = 0;
  for (const auto& c : r.cases) det_cases += c.verdict.detected;
  for (const auto& v : r.orbit_verdicts) det_orbit += v.detected;
  t.push_back({fmt::format("Design star ({}) detected everywhere", star),
               fmt::format("{} ({} of {} albedo cases, {} of {} orbit samples)", yes_no(r.detected_everywhere), det_cases,
                           r.cases.size(), det_orbit, r.orbit_verdicts.size())});
  t.push_back({"Smallest detection margin (S/N / threshold)", fmt::format("{} at {}", g3(r.min_margin), r.min_margin_where)});
  if (r.worst_focal.available)
    t.push_back({fmt::format("Worst focal stray irradiance (albedo + Sun, albedo case {}), by mechanism", r.worst_focal.where),
                 focal_breakdown_text(r.worst_focal)});
  t.push_back({fmt::format("Cleanliness level (IEST-STD-CC1246E) at which the design star ({}) is first missed", star),
               cleanliness_text(r.cleanliness)});
  d.table(t);
  d.paragraph(fmt::format(
      "Conventions: exit and focal irradiance = Σ over (θ, ψ) bins of E_n · PST (E_n the normal irradiance, no cos θ_a; "
      "docs/model.md §2). The {:g} W/m² requirement is applied to the Earth-albedo irradiance at the exit (as in the albedo "
      "paper); the Sun's share E_s · PST(θ_sun) is listed beside it and added to the stray light the detector sees. Errors "
      "are 1σ from the PST statistics.",
      req));

  d.heading("Baffle and optics");
  std::vector<std::string> optics_lines = {
      fmt::format("baffle: {}, {} parts, {} triangles", s.baffle_source, r.part_names.size(), r.triangles),
             fmt::format("materials: `{}`", fmt::join(s.scenario.strings("materials.assign"), "`, `")),
             fmt::format("optics: aperture radius {:g} mm, focal length {:g} mm; focal mask {} ({:.4g} mm²)",
                         s.aperture_radius_m * 1e3, s.focal_length_m * 1e3, s.focal_mask.describe(),
                         s.focal_mask.area_m2() * 1e6),
             fmt::format("PST: {} estimator, {} paths per receiver, {} angles {}..{}°, max order {}", r.pst_exit.method,
                         r.pst_exit.paths_per_angle, s.angles_deg.size(), s.angles_deg.front(), s.angles_deg.back(),
                         s.pst_options.max_order)};
  if (s.lens) optics_lines.push_back(lens_summary_text(summarize_lens(*s.lens, s.focal_mask)));
  if (!s.lens) {
    const raytrace::LensScatter* ls = s.lens_scatter && !s.lens_scatter->empty() ? s.lens_scatter.get() : nullptr;
    const Eigen::Vector3d normal(0, 0, -1);
    optics_lines.push_back(
        ls ? fmt::format("lens scatter (lumped in the aperture plane, docs/model.md §5.3): `{}`, TIS at normal incidence {} "
                         "(specular transmittance {:.6f})",
                         ls->description(), g3(ls->tis(normal)), ls->specular_transmittance(normal))
           : std::string("lens scatter: none (optics.lens_scatter = \"none\": no stray light reaches the detector through "
                         "the ideal lens unless the baffle is seen in the field)"));
  }
  d.bullets(optics_lines);

  d.heading("PST curve (selected angles; every angle in pst_exit.csv and pst_focal.csv)");
  std::vector<std::vector<std::string>> p = {
      {"θ [°]", "PST exit", "exit direct", "exit scattered", "PST focal", "focal scattered"}};
  const std::size_t n = r.pst_exit.points.size();
  const std::size_t stride = std::max<std::size_t>(1, n / 12);
  for (std::size_t i = 0; i < n; i += stride) {
    const auto& e = r.pst_exit.points[i];
    const auto& f = r.pst_focal.points[i];
    p.push_back({fmt::format("{:g}", e.theta_deg), pm(e.pst.mean, e.pst.std_error), g3(e.direct.mean), g3(e.scattered.mean),
                 pm(f.pst.mean, f.pst.std_error), g3(f.scattered.mean)});
  }
  d.table(p);
  std::size_t focal_scattered = 0;
  for (const auto& f : r.pst_focal.points) focal_scattered += f.scattered.mean > 0;
  const bool lumped = !s.lens && s.lens_scatter && !s.lens_scatter->empty();
  if (s.lens || lumped) {
    d.heading(s.lens ? "Focal PST through the traced lens, by mechanism (docs/cli.md by_mechanism)"
                     : "Focal PST through the ideal lens with its lumped scatter, by mechanism (docs/cli.md by_mechanism)");
    std::vector<std::vector<std::string>> m = {
        {"θ [°]", "PST focal", "direct", "baffle light", s.lens ? "lens-part scatter" : "lens scatter", "ghosts", "largest part"}};
    for (std::size_t i = 0; i < n; i += stride) {
      const auto& f = r.pst_focal.points[i];
      std::string top = "–";
      double best = 0.0;
      for (const auto& [name, v] : f.by_part)
        if (v > best) best = v, top = fmt::format("{} ({})", name, g3(v));
      m.push_back({fmt::format("{:g}", f.theta_deg), pm(f.pst.mean, f.pst.std_error), g3(f.by_mechanism[0]),
                   g3(f.by_mechanism[1]), g3(f.by_mechanism[2]), g3(f.by_mechanism[3]), top});
    }
    d.table(m);
    if (s.lens)
      d.paragraph("direct: no event but refraction; baffle light: scattered on baffle parts only; lens-part scatter: at "
                  "least one scatter on the lens's edges, mounts, stop or barrel; ghosts: at least one Fresnel, total "
                  "internal or detector reflection and no lens-part scatter. The columns sum to the PST.");
    else
      d.paragraph("direct: the specular beam through the ideal lens; baffle light: scattered on baffle parts only, "
                  "seen in the field; lens scatter: scattered into the field by the lumped lens scatter (the Sun's direct "
                  "light and baffle light alike; its terms are the lens_scatter:TERM parts); the columns sum to the PST.");
  } else if (focal_scattered == 0)
    d.paragraph(fmt::format(
        "The focal-plane PST has no scattered part at any of the {} angles ({} paths): traced back through the ideal "
        "lens, the detector mask sees no baffle surface (the vane tips clear the field envelope), so stray light on the "
        "detector can only come from scatter inside the optics, which the ideal lens does not model. The focal PST at "
        "θ = 0 exceeds 1 because it is the mean irradiance over the mask area, not over the aperture.",
        r.pst_focal.points.size(), r.pst_focal.paths_per_angle));

  d.heading("Albedo cases");
  d.paragraph(fmt::format("Reflectance {}, Earth radius {:g} km, E_s {:g} W/m², grid step {:.3g}°, Sun at (θ, Φ) = ({:g}°, {:g}°) in the orbit frame.",
                          s.grid.source(), s.earth_radius_m / 1e3, s.solar_w_m2, rad_to_deg(s.integration.step_rad),
                          rad_to_deg(s.sun_theta_rad), rad_to_deg(s.sun_phi_rad)));
  std::vector<std::vector<std::string>> a = {{"H [km]", "φ [°]", "E_G entrance [W/m²]", "E_exit albedo [W/m²]",
                                              "E_focal albedo [W/m²]", "Sun θ [°]", "E_exit Sun [W/m²]",
                                              "E_focal Sun [W/m²]", "meets req.", "S/N", "detected"}};
  for (const auto& c : r.cases)
    a.push_back({fmt::format("{:g}", c.altitude_km), fmt::format("{:g}", c.elevation_deg),
                 g3(c.albedo.entrance_irradiance_w_m2), pm(c.exit.irradiance_w_m2, c.exit.error_w_m2),
                 pm(c.focal.irradiance_w_m2, c.focal.error_w_m2),
                 c.sun_blocked ? std::string("eclipsed") : fmt::format("{:.1f}", c.sun_off_axis_deg),
                 g3(c.sun_exit.irradiance_w_m2), g3(c.sun_focal.irradiance_w_m2), yes_no(c.meets_requirement),
                 g3(c.verdict.snr), yes_no(c.verdict.detected) + (c.verdict.hv_cut ? " (HV cut)" : "")});
  d.table(a);

  d.heading("Orbit and detection");
  double e_max = 0;
  std::size_t eclipsed = 0;
  for (const auto& o : r.orbit) e_max = std::max(e_max, o.entrance_max_w_m2), eclipsed += o.eclipse;
  const Verdict& wv = r.orbit_verdicts[r.worst_orbit_index];
  d.bullets({fmt::format("orbit: {} km, inclination {:g}°, attitude {}, {} samples, {} in eclipse; max entrance albedo {} W/m²",
                         s.orbit.orbit.altitude_m / 1e3, rad_to_deg(s.orbit.orbit.inclination_rad), s.attitude_name,
                         r.orbit.size(), eclipsed, g3(e_max)),
             fmt::format("detector: {}, S/N threshold {:g}; at the worst orbit sample: stray power {} W{}, S/N {}, limiting "
                         "magnitude {:.2f}, {}",
                         s.detector, s.detection.snr_threshold, g3(wv.stray_power_w), s.detector == "array" ? " per pixel" : "",
                         g3(wv.snr), wv.limiting_magnitude, wv.detected ? "detected" : (wv.hv_cut ? "HV cut" : "not detected"))});

  if (!figures.empty()) {
    d.heading("Figures");
    for (const auto& f : figures) d.figure(f.file, f.caption, png_bytes(f.image));
  }
  d.heading("Run");
  std::vector<std::string> times;
  times.push_back(fmt::format("setup {:.2f} s", meta.setup_seconds));
  for (const auto& st : r.timings) times.push_back(fmt::format("{} {:.2f} s", st.stage, st.seconds));
  times.push_back(fmt::format("figures {:.2f} s", meta.figures_seconds));
  d.bullets({fmt::format("timings: {}", fmt::join(times, ", ")), fmt::format("threads: {} × {} MPI rank(s)", meta.threads, meta.mpi_ranks),
             "files: summary.json, pst_exit.csv, pst_focal.csv, albedo_cases.csv, detection.csv, orbit.csv"});
  return d;
}

json pst_json(const raytrace::PstCurve& c) {
  json pts = json::array();
  for (const auto& p : c.points)
    pts.push_back({{"theta_deg", p.theta_deg}, {"psi_deg", p.psi_deg}, {"pst", p.pst.mean}, {"pst_err", p.pst.std_error},
                   {"direct", p.direct.mean}, {"scattered", p.scattered.mean}, {"by_order", p.by_order},
                   {"truncated_fraction", p.truncated_fraction}});
  if (c.receiver == "focal") {
    const json full = pst_points_json(c);  // the same by_mechanism as `stray pst --json`
    for (std::size_t i = 0; i < pts.size(); ++i) pts[i]["by_mechanism"] = full[i]["by_mechanism"];
  }
  return {{"receiver", c.receiver}, {"method", c.method}, {"rays", c.paths_per_angle}, {"points", pts}};
}

json verdict_json(const Verdict& v) {
  return {{"focal_stray_irradiance_w_m2", v.focal_irradiance_w_m2}, {"stray_power_w", v.stray_power_w}, {"snr", v.snr},
          {"threshold", v.threshold}, {"margin", v.margin}, {"limiting_magnitude", v.limiting_magnitude},
          {"detected", v.detected}, {"hv_cut", v.hv_cut}};
}

}  // namespace

std::string albedo_cases_csv(const ChainResult& r) {
  std::string t =
      "altitude_km,elevation_deg,entrance_irradiance_w_m2,normal_irradiance_w_m2,exit_irradiance_w_m2,"
      "exit_irradiance_err_w_m2,focal_irradiance_w_m2,focal_irradiance_err_w_m2,sun_off_axis_deg,sun_blocked,"
      "sun_exit_irradiance_w_m2,sun_focal_irradiance_w_m2,meets_requirement\n";
  for (const auto& c : r.cases)
    t += fmt::format("{},{},{:.9g},{:.9g},{:.9g},{:.4g},{:.9g},{:.4g},{:.6g},{},{:.9g},{:.9g},{}\n", c.altitude_km,
                     c.elevation_deg, c.albedo.entrance_irradiance_w_m2, c.albedo.normal_irradiance_w_m2,
                     c.exit.irradiance_w_m2, c.exit.error_w_m2, c.focal.irradiance_w_m2, c.focal.error_w_m2,
                     c.sun_off_axis_deg, c.sun_blocked ? 1 : 0, c.sun_exit.irradiance_w_m2, c.sun_focal.irradiance_w_m2,
                     c.meets_requirement ? 1 : 0);
  return t;
}

std::string detection_csv(const ChainResult& r) {
  std::string t =
      "source,altitude_km,elevation_deg,time_s,focal_stray_irradiance_w_m2,stray_power_w,snr,threshold,margin,"
      "limiting_magnitude,detected,hv_cut\n";
  auto row = [&](const std::string& src, const std::string& h, const std::string& e, const std::string& time,
                 const Verdict& v) {
    t += fmt::format("{},{},{},{},{:.9g},{:.9g},{:.9g},{},{:.9g},{:.6g},{},{}\n", src, h, e, time, v.focal_irradiance_w_m2,
                     v.stray_power_w, v.snr, v.threshold, v.margin, v.limiting_magnitude, v.detected ? 1 : 0,
                     v.hv_cut ? 1 : 0);
  };
  for (const auto& c : r.cases) row("case", fmt::format("{}", c.altitude_km), fmt::format("{}", c.elevation_deg), "", c.verdict);
  for (std::size_t i = 0; i < r.orbit.size(); ++i)
    row("orbit", "", "", fmt::format("{:.3f}", r.orbit[i].time_s), r.orbit_verdicts[i]);
  return t;
}

std::string orbit_csv(const ChainResult& r) {
  std::string t =
      "time_s,arg_latitude_deg,subsat_lat_deg,subsat_lon_deg,sun_off_axis_deg,eclipse,entrance_irradiance_max_w_m2,"
      "exit_irradiance_max_w_m2,exit_irradiance_err_w_m2,focal_irradiance_max_w_m2,focal_irradiance_err_w_m2,"
      "sun_exit_irradiance_w_m2,sun_focal_irradiance_w_m2\n";
  for (const auto& o : r.orbit)
    t += fmt::format("{:.3f},{:.4f},{:.4f},{:.4f},{:.4f},{},{:.9g},{:.9g},{:.4g},{:.9g},{:.4g},{:.9g},{:.9g}\n", o.time_s,
                     rad_to_deg(o.arg_latitude_rad), rad_to_deg(o.subsatellite_lat_rad),
                     rad_to_deg(o.subsatellite_lon_rad), rad_to_deg(o.sun_off_axis_rad), o.eclipse ? 1 : 0,
                     o.entrance_max_w_m2, o.exit_max_w_m2, o.exit_err_w_m2, o.focal_max_w_m2, o.focal_err_w_m2,
                     o.sun_exit_w_m2, o.sun_focal_w_m2);
  return t;
}

json summary_json(const RunSetup& s, const ChainResult& r, const RunMeta& meta) {
  json required = json::array();
  for (const auto& q : r.required)
    required.push_back({{"altitude_km", q.altitude_km},
                        {"lowest_elevation_deg", q.elevation_deg ? json(*q.elevation_deg) : json(nullptr)},
                        {"exit_irradiance_w_m2", q.exit_irradiance_w_m2},
                        {"exit_irradiance_err_w_m2", q.exit_irradiance_err_w_m2}});
  json cases = json::array();
  for (const auto& c : r.cases)
    cases.push_back({{"altitude_km", c.altitude_km},
                     {"elevation_deg", c.elevation_deg},
                     {"entrance_irradiance_w_m2", c.albedo.entrance_irradiance_w_m2},
                     {"normal_irradiance_w_m2", c.albedo.normal_irradiance_w_m2},
                     {"exit_irradiance_w_m2", c.exit.irradiance_w_m2},
                     {"exit_irradiance_err_w_m2", c.exit.error_w_m2},
                     {"focal_irradiance_w_m2", c.focal.irradiance_w_m2},
                     {"focal_irradiance_err_w_m2", c.focal.error_w_m2},
                     {"sun_exit_irradiance_w_m2", c.sun_exit.irradiance_w_m2},
                     {"sun_focal_irradiance_w_m2", c.sun_focal.irradiance_w_m2},
                     {"meets_requirement", c.meets_requirement},
                     {"detection", verdict_json(c.verdict)}});
  const auto& w = r.orbit[r.worst_orbit_index];
  json timings = json::object();
  timings["setup"] = meta.setup_seconds;
  for (const auto& st : r.timings) timings[st.stage] = st.seconds;
  timings["figures"] = meta.figures_seconds;
  json out = {{"version", meta.version},
          {"git_revision", meta.git_revision},
          {"git_revision_source", meta.git_revision_source},
          {"seed", meta.seed},
          {"threads", meta.threads},
          {"mpi_ranks", meta.mpi_ranks},
          {"quick", s.quick},
          {"scenario_file", meta.scenario_file},
          {"scenario", s.scenario.to_json()},
          {"timings_s", timings},
          {"headline",
           {{"exclusion_angle_deg", s.exclusion_angle_deg},
            {"pst_exit_at_exclusion", r.pst_exit_at_exclusion},
            {"pst_exit_at_exclusion_err", r.pst_exit_at_exclusion_err},
            {"pst_focal_at_exclusion", r.pst_focal_at_exclusion},
            {"pst_focal_at_exclusion_err", r.pst_focal_at_exclusion_err},
            {"paths_at_exclusion",
             {{"top", r.paths_at_exclusion.paths.size()},
              {"paths_traced", r.paths_at_exclusion.paths_traced},
              {"forward_pst", r.paths_at_exclusion.pst},
              {"forward_pst_err", r.paths_at_exclusion.pst_err},
              {"top_share", r.paths_at_exclusion.top_share()}}},
            {"requirement_w_m2", s.requirement_w_m2},
            {"required_elevation", required},
            {"worst_orbit_time_s", w.time_s},
            {"worst_orbit_focal_w_m2", r.worst_orbit_focal_w_m2},
            {"worst_orbit_exit_w_m2", r.worst_orbit_exit_w_m2},
            {"worst_orbit_exit_time_s", r.orbit[r.worst_orbit_exit_index].time_s},
            {"worst_orbit_exit_albedo_w_m2", r.worst_orbit_exit_albedo_w_m2},
            {"detected_everywhere", r.detected_everywhere},
            {"min_margin", r.min_margin},
            {"min_margin_where", r.min_margin_where}}},
          {"cases", cases},
          {"pst_exit", pst_json(r.pst_exit)},
          {"pst_focal", pst_json(r.pst_focal)}};
  if (s.lens) out["lens"] = lens_summary_json(summarize_lens(*s.lens, s.focal_mask));
  else out["lens_scatter"] = lens_scatter_json(s.lens_scatter && !s.lens_scatter->empty() ? s.lens_scatter.get() : nullptr);
  if (r.worst_focal.available) {
    json mech = json::object(), terms = json::object();
    for (std::size_t m = 0; m < raytrace::kMechanismNames.size(); ++m)
      mech[raytrace::kMechanismNames[m]] = r.worst_focal.by_mechanism_w_m2[m];
    for (const auto& [name, v] : r.worst_focal.lens_terms_w_m2) terms[name] = v;
    out["headline"]["worst_focal"] = {{"where", r.worst_focal.where},
                                      {"focal_irradiance_w_m2", r.worst_focal.total_w_m2},
                                      {"focal_irradiance_err_w_m2", r.worst_focal.total_err_w_m2},
                                      {"by_mechanism_w_m2", mech},
                                      {"by_lens_scatter_term_w_m2", terms}};
  }
  const CleanlinessLimit& c = r.cleanliness;
  json cl = {{"computed", c.computed}};
  if (!c.computed) cl["reason"] = c.reason;
  else {
    cl["levels_now"] = c.levels_now;
    cl["failing_level"] = c.failing_level ? json(*c.failing_level) : json(nullptr);
    cl["fails_at_every_level"] = c.fails_at_every_level;
    cl["where"] = c.where;
    cl["margin_below_limit"] = c.margin_at_limit;
    cl["evaluations"] = c.evaluations;
  }
  out["headline"]["cleanliness_limit"] = cl;
  return out;
}

void write_run_outputs(const std::filesystem::path& dir, const RunSetup& s, const ChainResult& r,
                       const std::vector<RunFigure>& figures, const RunMeta& meta) {
  auto text = [&](const char* name, const std::string& body) {
    write_file_atomically(dir / name, [&](std::ostream& out) { out << body; });
  };
  text("pst_exit.csv", pst_csv(r.pst_exit));
  text("pst_focal.csv", pst_csv(r.pst_focal));
  text("albedo_cases.csv", albedo_cases_csv(r));
  text("detection.csv", detection_csv(r));
  text("orbit.csv", orbit_csv(r));
  text("summary.json", summary_json(s, r, meta).dump(2) + "\n");
  for (const auto& f : figures)
    write_file_atomically(dir / f.file, [&](std::ostream& out) { out << png_bytes(f.image); });
  const Document doc = build_document(s, r, figures, meta);
  text("report.md", doc.markdown());
  text("report.html", doc.html());
}

}  // namespace stray::study
