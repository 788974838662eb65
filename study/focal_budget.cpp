#include "study/focal_budget.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/units.h"
#include "raytrace/particle_scatter.h"
#include "study/chain.h"

namespace stray::study {
namespace {

constexpr double kMinLevel = 1.0, kMaxLevel = 1000.0;

albedo::AlbedoScene case_scene(const RunSetup& s, const AlbedoCase& c) {
  return albedo::orbit_frame_scene(s.earth_radius_m, c.altitude_km * kKmToM, deg_to_rad(c.elevation_deg), s.sun_theta_rad,
                                   s.sun_phi_rad, {}, s.solar_w_m2);
}

// A focal curve with each point's value replaced by value(point).
template <typename F>
albedo::PstTable table_of(const raytrace::PstCurve& curve, F value) {
  std::vector<albedo::PstSample> samples;
  for (const auto& p : curve.points)
    samples.push_back({deg_to_rad(p.theta_deg), deg_to_rad(p.psi_deg), value(p), 0.0});
  return albedo::PstTable(std::move(samples), "pst_focal part");
}

double part_value(const raytrace::PstPoint& p, const std::string& name) {
  for (const auto& [n, v] : p.by_part)
    if (n == name) return v;
  return 0.0;
}

// Every lens-scatter term's by_part name with the term: the ideal lens's lumped terms
// ("lens_scatter:cl:300"), or each term of each scattering surface of a traced lens ("lens_s3:cl:300").
std::vector<std::pair<std::string, const raytrace::LensScatter::Term*>> lens_terms(const RunSetup& s) {
  std::vector<std::pair<std::string, const raytrace::LensScatter::Term*>> out;
  if (s.lens)
    for (const auto& surface : s.lens->lens.surfaces)
      if (surface.scatter)
        for (std::size_t i = 0; i < surface.scatter->transmitted.term_count(); ++i) {
          const auto& t = surface.scatter->transmitted.term(i);
          out.emplace_back(surface.name + ":" + t.description, &t);
        }
  if (s.lens_scatter)
    for (std::size_t i = 0; i < s.lens_scatter->term_count(); ++i)
      out.emplace_back("lens_scatter:" + s.lens_scatter->term(i).description, &s.lens_scatter->term(i));
  return out;
}

// The cl terms among them: their by_part names and levels.
std::vector<std::pair<std::string, double>> particle_terms(const RunSetup& s) {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& [name, t] : lens_terms(s))
    if (t->kind == raytrace::LensScatter::TermKind::particles) out.emplace_back(name, t->level);
  return out;
}

struct Verdicts {
  bool detected = true;
  double min_margin = 1e308;
  std::string where;
};

// Every albedo case and orbit sample through `focal`, as run_chain does.
Verdicts verdicts_with(const RunSetup& s, const ChainResult& r, const albedo::PstTable& focal) {
  Verdicts v;
  for (const auto& c : r.cases) {
    const albedo::AlbedoScene scene = case_scene(s, c);
    const double e = albedo::convolve(c.albedo.spectrum, focal).irradiance_w_m2 +
                     albedo::sun_through_pst(scene, focal).irradiance_w_m2;
    const Verdict d = detect(s, e);
    if (!d.detected && v.detected) v.where = fmt::format("albedo case H = {} km, φ = {}°", c.altitude_km, c.elevation_deg);
    v.detected = v.detected && d.detected;
    v.min_margin = std::min(v.min_margin, d.margin);
  }
  albedo::OrbitSweepSettings orbit = s.orbit;
  orbit.exit_pst = nullptr;
  orbit.focal_pst = &focal;
  for (const auto& o : albedo::sweep_orbit(s.grid, orbit)) {
    const Verdict d = detect(s, o.focal_max_w_m2 + o.sun_focal_w_m2);
    if (!d.detected && v.detected) v.where = fmt::format("orbit t = {:.0f} s", o.time_s);
    v.detected = v.detected && d.detected;
    v.min_margin = std::min(v.min_margin, d.margin);
  }
  return v;
}

}  // namespace

FocalBreakdown worst_focal_breakdown(const RunSetup& s, const ChainResult& r) {
  FocalBreakdown b;
  const AlbedoCase* worst = nullptr;
  for (const auto& c : r.cases)
    if (!worst || c.focal.irradiance_w_m2 + c.sun_focal.irradiance_w_m2 >
                      worst->focal.irradiance_w_m2 + worst->sun_focal.irradiance_w_m2)
      worst = &c;
  if (!worst) return b;
  b.available = true;
  b.where = fmt::format("H = {} km, φ = {}°", worst->altitude_km, worst->elevation_deg);
  b.total_w_m2 = worst->focal.irradiance_w_m2 + worst->sun_focal.irradiance_w_m2;
  b.total_err_w_m2 = std::hypot(worst->focal.error_w_m2, worst->sun_focal.error_w_m2);
  const albedo::AlbedoScene scene = case_scene(s, *worst);
  auto through = [&](const albedo::PstTable& t) {
    return albedo::convolve(worst->albedo.spectrum, t).irradiance_w_m2 + albedo::sun_through_pst(scene, t).irradiance_w_m2;
  };
  for (std::size_t m = 0; m < b.by_mechanism_w_m2.size(); ++m)
    b.by_mechanism_w_m2[m] = through(table_of(r.pst_focal, [&](const raytrace::PstPoint& p) { return p.by_mechanism[m]; }));
  for (const auto& entry : lens_terms(s)) {  // no structured binding: clang 14 cannot capture one
    const std::string& name = entry.first;
    const raytrace::LensScatter::Term* t = entry.second;
    const double w = through(table_of(r.pst_focal, [&](const raytrace::PstPoint& p) { return part_value(p, name); }));
    // The lumped terms by their own description; a traced lens's by surface and term.
    b.lens_terms_w_m2.emplace_back(s.lens ? name : t->description, w);
    auto same = [&](const FocalBreakdown::TermTotal& e) { return e.term == t->description; };
    auto it = std::find_if(b.by_term.begin(), b.by_term.end(), same);
    if (it == b.by_term.end()) it = b.by_term.insert(b.by_term.end(), {t->description, 0.0, 0});
    it->w_m2 += w;
    ++it->surfaces;
  }
  return b;
}

CleanlinessLimit cleanliness_limit(const RunSetup& s, const ChainResult& r) {
  CleanlinessLimit out;
  const auto terms = particle_terms(s);
  if (terms.empty()) {
    out.reason = s.lens ? "no surface of the traced lens has a cl:LEVEL term (optics.surface_scatter, or the lens file's "
                          "cleanliness_level)"
                        : "optics.lens_scatter has no cl:LEVEL term";
    return out;
  }
  out.computed = true;
  for (const auto& t : terms)
    if (std::find(out.levels_now.begin(), out.levels_now.end(), t.second) == out.levels_now.end())
      out.levels_now.push_back(t.second);
  auto focal_at = [&](double level) {
    return table_of(r.pst_focal, [&](const raytrace::PstPoint& p) {
      double v = p.pst.mean;
      for (const auto& [name, now] : terms) {
        const double share = part_value(p, name);
        v += share * (raytrace::covered_fraction(level) / raytrace::covered_fraction(now) - 1.0);
      }
      return std::max(0.0, v);
    });
  };
  auto trial = [&](double level) {
    ++out.evaluations;
    return verdicts_with(s, r, focal_at(level));
  };
  const Verdicts lo = trial(kMinLevel);
  if (!lo.detected) {
    out.fails_at_every_level = true;
    out.failing_level = kMinLevel;
    out.where = lo.where;
    return out;
  }
  const Verdicts hi = trial(kMaxLevel);
  if (hi.detected) {
    out.margin_at_limit = hi.min_margin;
    return out;  // detected up to the standard's top level
  }
  // Bisection in log10 L: detected at a, missed at b.
  double a = std::log10(kMinLevel), b = std::log10(kMaxLevel);
  Verdicts at_a = lo, at_b = hi;
  while (b - a > std::log10(1.001)) {
    const double m = 0.5 * (a + b);
    const Verdicts v = trial(std::pow(10.0, m));
    if (v.detected) a = m, at_a = v;
    else b = m, at_b = v;
  }
  out.failing_level = std::pow(10.0, b);
  out.margin_at_limit = at_a.min_margin;
  out.where = at_b.where;
  return out;
}

}  // namespace stray::study
