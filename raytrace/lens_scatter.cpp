#include "raytrace/lens_scatter.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <memory>
#include <map>
#include <mutex>
#include <sstream>

#include <fmt/format.h>

#include "core/checkpoint.h"
#include "core/error.h"
#include "geometry/input_limits.h"
#include "core/units.h"
#include "optics/glass_catalog.h"
#include "raytrace/particle_scatter.h"
#include "raytrace/scatter_model.h"

namespace stray::raytrace {
namespace {

constexpr double kMaxLevel = 1000.0;  // IEST-STD-CC1246E tabulates levels 1 … 1000
constexpr double kMinTableBsdf = 1e-30, kMaxTableBsdf = 1e12;  // a measured BSDF's plausible range, 1/sr
constexpr double kMaxTableSlope = 20.0;  // |d ln f / d ln Δβ| between rows (measured lobes: within ±4)

double incidence(const Eigen::Vector3d& d) { return std::acos(std::clamp(-d.z(), 0.0, 1.0)); }
Eigen::Vector2d beta_of(const Eigen::Vector3d& d) { return {d.x(), d.y()}; }
Eigen::Vector3d down_of(const Eigen::Vector2d& b) {
  return {b.x(), b.y(), -std::sqrt(std::max(0.0, 1.0 - b.squaredNorm()))};
}

// The directional integral Z(θi) of a lobe, tabulated.
IncidenceTable disk_table(const RadialLobe& lobe) {
  return IncidenceTable([&](double theta) { return lobe.disk_integral(std::sin(theta)); });
}

// A lobe and its disk-integral table, built once per process for each analytic shape (they take a
// fraction of a second; a sweep, a bisection or a test parses the same shapes again). Tables are
// read every time (the file may change).
struct Shape {
  RadialLobe lobe;
  IncidenceTable disk;
};
const Shape& analytic_shape(const std::string& key, const std::function<RadialLobe()>& build) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<Shape>> cache;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(key);
    if (it != cache.end()) return *it->second;
  }
  auto shape = std::make_unique<Shape>();
  shape->lobe = build();
  shape->disk = disk_table(shape->lobe);
  const std::lock_guard<std::mutex> lock(mutex);
  return *cache.try_emplace(key, std::move(shape)).first->second;  // a racing builder's copy is equal
}

}  // namespace

RadialLobe LensScatter::read_table(std::istream& in, const std::string& file) {
  std::string line;
  int line_no = 0;
  bool angle = false, header = false;
  std::vector<double> r, h;
  // Bounded (issue 18): lines of at most 4 KiB, at most 1e6 rows (docs/cli.md "Size limits").
  constexpr std::size_t kMaxTableLine = 4096, kMaxTableRows = 1'000'000;
  while (geometry::read_bounded_line(in, line, kMaxTableLine, file, static_cast<std::size_t>(line_no) + 1)) {
    ++line_no;
    if (r.size() >= kMaxTableRows)
      throw_input_error("{}:{}: more than {} rows (the limit of a lens scatter table)", file, line_no, kMaxTableRows);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::string text = line.substr(first);
    text.erase(std::remove_if(text.begin(), text.end(), [](char ch) { return ch == ' ' || ch == '\t'; }), text.end());
    if (!header) {
      if (text == "delta_beta,bsdf_sr") angle = false;
      else if (text == "angle_deg,bsdf_sr") angle = true;
      else
        throw_input_error("{}:{}: the header must be 'delta_beta,bsdf_sr' or 'angle_deg,bsdf_sr' (got '{}')",
                          file, line_no, text);
      header = true;
      continue;
    }
    const std::string where = fmt::format("{}:{}", file, line_no);
    const std::vector<double> v = parse_number_list(text, where);
    if (v.size() != 2) throw_input_error("{}: expected 2 columns, got {}", where, v.size());
    double x = v[0];
    if (angle) {
      if (!(x > 0 && x < 90)) throw_input_error("{}: angle_deg must be in (0, 90) (got {})", where, x);
      x = std::sin(deg_to_rad(x));
    } else if (!(x > 0 && x <= 2)) {
      throw_input_error("{}: delta_beta must be in (0, 2] (got {})", where, x);
    }
    if (!(v[1] >= kMinTableBsdf && v[1] <= kMaxTableBsdf))
      throw_input_error("{}: bsdf_sr must be in [{:g}, {:g}] 1/sr (got {})", where, kMinTableBsdf, kMaxTableBsdf, v[1]);
    if (!r.empty() && !(x > r.back()))
      throw_input_error("{}: {} must increase from row to row", where, angle ? "angle_deg" : "delta_beta");
    if (!r.empty()) {
      const double slope = std::log(v[1] / h.back()) / std::log(x / r.back());
      if (!(std::abs(slope) <= kMaxTableSlope))
        throw_input_error("{}: the BSDF changes as delta_beta^{:.4g} from the row before (|slope| at most {:g} in log-log)",
                          where, slope, kMaxTableSlope);
    }
    r.push_back(x);
    h.push_back(v[1]);
  }
  if (!header) throw_input_error("{}: empty lens scatter table (no header line)", file);
  if (r.size() < 2) throw_input_error("{}: a lens scatter table needs at least two rows (got {})", file, r.size());
  if (r.size() > 10000) throw_input_error("{}: {} rows (at most 10000)", file, r.size());
  // The last segment's power law continues to Δβ = 2: it must stay a BSDF too.
  const std::size_t n = r.size();
  if (r.back() < 2.0) {
    const double p = std::log(h[n - 1] / h[n - 2]) / std::log(r[n - 1] / r[n - 2]);
    const double end = h.back() * std::pow(2.0 / r.back(), p);
    if (!(end >= kMinTableBsdf && end <= kMaxTableBsdf))
      throw_input_error("{}: the last two rows' power law (slope {:.4g}) reaches {:.3g} 1/sr at delta_beta = 2, "
                        "outside [{:g}, {:g}]; add rows further out", file, p, end, kMinTableBsdf, kMaxTableBsdf);
  }
  return RadialLobe::from_points(std::move(r), std::move(h));
}

namespace {

LensScatter::Term parse_term(std::string_view text, std::string_view context, double wavelength_m,
                             const std::filesystem::path& base_dir, const LensScatter::ParseOptions& options) {
  const std::size_t colon = text.find(':');
  const std::string_view name = text.substr(0, colon);
  const std::string_view params = colon == std::string_view::npos ? std::string_view{} : text.substr(colon + 1);
  const std::string where = fmt::format("{} term '{}'", context, text);
  if (colon == std::string_view::npos || params.empty())
    throw_input_error("{}: needs parameters (abg:A,B,G | table:FILE.csv | roughness:SIGMA_NM | cl:LEVEL)", where);
  LensScatter::Term t;
  t.description = std::string(text);
  auto numbers = [&](std::size_t lo, std::size_t hi) {
    auto v = parse_number_list(params, where);
    if (v.size() < lo || v.size() > hi)
      throw_input_error("{}: takes {} to {} parameter(s), got {}", where, lo, hi, v.size());
    return v;
  };
  auto surfaces = [&](const std::vector<double>& v, std::size_t at) {
    if (options.one_surface && v.size() > at && v[at] != 1.0)
      throw_input_error("{}: SURFACES must be 1 on a lens surface (each surface states its own scatter), got {}", where, v[at]);
    const double n = v.size() > at ? v[at] : 1.0;
    if (!(n >= 1 && n <= 100 && n == std::floor(n)))
      throw_input_error("{}: SURFACES must be a whole number in [1, 100] (got {})", where, n);
    return n;
  };
  if (name == "abg") {
    const auto v = numbers(3, 3);
    const double a = v[0], b = v[1], g = v[2];
    if (!(a > 0)) throw_input_error("{}: A must be positive (got {})", where, a);
    if (!(b > 0)) throw_input_error("{}: B must be positive (got {})", where, b);
    if (!(g > 0 && g <= 4)) throw_input_error("{}: g must be in (0, 4] (got {})", where, g);
    const double shoulder = std::pow(b, 1.0 / g);
    if (!(shoulder > 1e-9)) throw_input_error("{}: B^(1/g) = {} is below 1e-9: the lobe is narrower than any lens", where, shoulder);
    // A measured BSDF's plausible range (as for tables): a higher peak takes the disk integral's
    // quadrature minutes to resolve, and no lens scatters like that.
    if (!(a / b <= kMaxTableBsdf))
      throw_input_error("{}: the peak A/B = {:.3g} 1/sr exceeds {:g} 1/sr", where, a / b, kMaxTableBsdf);
    t.kind = LensScatter::TermKind::abg;
    const Shape& shape = analytic_shape(fmt::format("abg:{:a},{:a},{:a}", a, b, g), [&] {
      return RadialLobe::from_function([&](double r) { return a / (b + std::pow(r, g)); }, std::min(1e-2, 1e-2 * shoulder));
    });
    t.lobe = shape.lobe;
    t.lobe_disk = shape.disk;
  } else if (name == "table") {
    std::filesystem::path file{std::string(params)};
    if (file.is_relative() && !base_dir.empty()) file = base_dir / file;
    t.kind = LensScatter::TermKind::table;
    note_input_file(file);
    std::ifstream in(file);
    if (!in) throw_input_error("{}: cannot open lens scatter table '{}'", where, file.string());
    t.lobe = LensScatter::read_table(in, file.string());
    t.lobe_disk = disk_table(t.lobe);
  } else if (name == "roughness") {
    const auto v = numbers(1, 4);
    const double sigma_m = v[0] * 1e-9;
    if (!(v[0] > 0 && v[0] <= 100)) throw_input_error("{}: SIGMA_NM must be in (0, 100] nm (got {})", where, v[0]);
    t.surfaces = surfaces(v, 1);
    const double l = v.size() > 2 ? v[2] : 0.01, s = v.size() > 3 ? v[3] : -2.0;
    if (!(l > 1e-6 && l <= 1)) throw_input_error("{}: Harvey L must be in (1e-6, 1] (got {})", where, l);
    if (!(s < 0 && s >= -4)) throw_input_error("{}: Harvey S must be in [-4, 0) (got {})", where, s);
    double step = options.index_step;
    if (!(step > 0)) {
      try {
        step = optics::GlassCatalog::standard().index("N-BK7", wavelength_m) - 1.0;
      } catch (const InputError& e) {
        throw_input_error("{}: the N-BK7 index at {:g} nm: {}", where, wavelength_m * 1e9, e.what());
      }
    }
    const double x = 2 * kPi * step * sigma_m / wavelength_m;
    t.kind = LensScatter::TermKind::roughness;
    t.tis_normal = t.surfaces * x * x;
    const Shape& shape = analytic_shape(fmt::format("harvey:{:a},{:a}", l, s), [&] {
      return RadialLobe::from_function([&](double r) { return std::pow(1 + (r / l) * (r / l), 0.5 * s); }, 1e-2 * l);
    });
    t.lobe = shape.lobe;
    t.lobe_disk = shape.disk;
  } else if (name == "cl") {
    const auto v = numbers(1, 2);
    if (!(v[0] >= 1 && v[0] <= kMaxLevel))
      throw_input_error("{}: LEVEL must be in [1, {}] (IEST-STD-CC1246E), got {}", where, kMaxLevel, v[0]);
    t.surfaces = surfaces(v, 1);
    t.kind = LensScatter::TermKind::particles;
    t.level = v[0];
    t.tis_normal = t.surfaces * covered_fraction(t.level);
    t.absorbed = t.tis_normal;
    const Shape& shape = analytic_shape(fmt::format("particles:{:a}", wavelength_m),
                                        [&] { return particle_diffraction_lobe(wavelength_m); });
    t.lobe = shape.lobe;
    t.lobe_disk = shape.disk;
  } else {
    throw_input_error("{}: unknown lens scatter model '{}' (none, abg:A,B,G, table:FILE.csv, "
                      "roughness:SIGMA_NM[,SURFACES[,L[,S]]], cl:LEVEL[,SURFACES])", where, name);
  }
  return t;
}

}  // namespace

double LensScatter::Term::total(double theta_i_rad) const {
  switch (kind) {
    case TermKind::abg:
    case TermKind::table: return lobe_disk(theta_i_rad);
    case TermKind::roughness: {
      const double c = std::cos(theta_i_rad);
      return tis_normal * c * c;
    }
    case TermKind::particles: return tis_normal;
  }
  return 0.0;
}

LensScatter LensScatter::parse(std::string_view text, std::string_view context, double wavelength_m,
                               const std::filesystem::path& base_dir, const ParseOptions& options) {
  LensScatter s;
  if (text == "none") return s;
  if (!(wavelength_m > 0 && std::isfinite(wavelength_m)))
    throw_input_error("{}: the wavelength must be positive (got {} nm)", context, wavelength_m * 1e9);
  std::size_t begin = 0;
  while (true) {
    const std::size_t plus = text.find('+', begin);
    const std::string_view piece = text.substr(begin, plus == std::string_view::npos ? std::string_view::npos : plus - begin);
    if (piece.empty()) throw_input_error("{}: empty term in '{}' (terms are joined by '+')", context, text);
    if (piece == "none") throw_input_error("{}: 'none' cannot be summed with other terms", context);
    for (const Term& t : s.terms_)
      if (t.description == piece)
        throw_input_error("{}: term '{}' appears twice in '{}' ({})", context, piece, text,
                          options.one_surface ? "give it once: one surface" : "write SURFACES instead, e.g. cl:300,2");
    s.terms_.push_back(parse_term(piece, context, wavelength_m, base_dir, options));
    if (plus == std::string_view::npos) break;
    begin = plus + 1;
  }
  if (s.terms_.size() > kMaxTerms)
    throw_input_error("{}: '{}' has {} terms (at most {})", context, text, s.terms_.size(), kMaxTerms);
  // Power: the terms' scatter and absorption together must leave a non-negative specular beam.
  for (int i = 0; i < IncidenceTable::kNodes; ++i) {
    const double theta = 0.5 * kPi * i / (IncidenceTable::kNodes - 1);
    double out = 0.0;
    for (const Term& t : s.terms_) out += t.total(theta) + t.absorbed;
    if (!(out <= 1.0))  // also NaN
      throw_input_error("{}: '{}' scatters and absorbs {:.6g} > 1 of the light at incidence {:.3g}° "
                        "(more than it receives)", context, text, out, rad_to_deg(theta));
  }
  s.description_ = std::string(text);
  return s;
}

double LensScatter::tis(const Eigen::Vector3d& d_in) const {
  const double th = incidence(d_in);
  double sum = 0.0;
  for (const Term& t : terms_) sum += t.total(th);
  return sum;
}

double LensScatter::absorbed() const {
  double sum = 0.0;
  for (const Term& t : terms_) sum += t.absorbed;
  return sum;
}

double LensScatter::specular_transmittance(const Eigen::Vector3d& d_in) const {
  if (terms_.empty()) return 1.0;
  const double th = incidence(d_in);
  double out = 0.0;
  for (const Term& t : terms_) out += t.total(th) + t.absorbed;
  return std::max(0.0, 1.0 - out);
}

double LensScatter::eval(const Eigen::Vector3d& d_in, const Eigen::Vector3d& d_out) const {
  return d_in.z() < 0 ? eval(incident(d_in), d_out) : 0.0;
}

double LensScatter::pdf(const Eigen::Vector3d& d_in, const Eigen::Vector3d& d_out) const {
  return d_in.z() < 0 ? pdf(incident(d_in), d_out) : 0.0;
}

double LensScatter::pdf(const Incident& in, const Eigen::Vector3d& d_out) const {
  if (!(in.tis > 0) || !(d_out.z() < 0)) return 0.0;
  return eval(in, d_out) * (-d_out.z()) / in.tis;
}

LensScatter::Incident LensScatter::incident(const Eigen::Vector3d& d_in) const { return incident(d_in, incidence(d_in)); }

LensScatter::Incident LensScatter::incident(const Eigen::Vector3d& d_center, double theta_tis_rad) const {
  Incident in;
  in.beta = beta_of(d_center);
  in.theta_rad = incidence(d_center);
  for (std::size_t i = 0; i < terms_.size(); ++i) {
    const Term& t = terms_[i];
    const double z = t.lobe_disk(in.theta_rad);
    // abg and table: the BSDF as given about its centre; roughness: the TIS at the incidence.
    const bool as_given = t.kind == TermKind::abg || t.kind == TermKind::table;
    in.total[i] = as_given ? z : t.total(theta_tis_rad);
    in.scale[i] = z > 0 ? in.total[i] / z : 0.0;
    in.tis += in.total[i];
  }
  return in;
}

double LensScatter::eval(const Incident& in, const Eigen::Vector3d& d_out, double* per_term) const {
  if (!(d_out.z() < 0)) {
    if (per_term) std::fill(per_term, per_term + terms_.size(), 0.0);
    return 0.0;
  }
  const double r = (beta_of(d_out) - in.beta).norm();
  double f = 0.0;
  for (std::size_t i = 0; i < terms_.size(); ++i) {
    const double fi = in.scale[i] > 0 ? in.scale[i] * terms_[i].lobe.eval(r) : 0.0;
    if (per_term) per_term[i] = fi;
    f += fi;
  }
  return f;
}

LensScatter::Sample LensScatter::sample(const Incident& in, Rng& rng) const {
  Sample s;
  if (!(in.tis > 0)) return s;
  double u = rng.uniform() * in.tis;
  std::size_t pick = terms_.size() - 1;
  for (std::size_t i = 0; i < terms_.size(); ++i) {
    if (u < in.total[i]) {
      pick = i;
      break;
    }
    u -= in.total[i];
  }
  Eigen::Vector2d beta;
  if (!terms_[pick].lobe.sample(in.beta, rng, beta)) return s;
  s.direction = down_of(beta);
  if (!(s.direction.z() < 0)) return s;
  s.term = pick;
  s.pdf_sr = pdf(in, s.direction);
  s.valid = s.pdf_sr > 0;
  return s;
}

LensScatter::Sample LensScatter::sample(const Eigen::Vector3d& d_in, Rng& rng) const {
  if (!(d_in.z() < 0)) return {};
  return sample(incident(d_in), rng);
}

LensScatter::Incoming LensScatter::sample_incoming(const Eigen::Vector3d& d_out, Rng& rng) const {
  Incoming in;
  const double th_out = incidence(d_out);
  const double total = tis(d_out);
  if (!(total > 0)) return in;
  double u = rng.uniform() * total;
  std::size_t pick = terms_.size() - 1;
  for (std::size_t i = 0; i < terms_.size(); ++i) {
    const double ti = terms_[i].total(th_out);
    if (u < ti) {
      pick = i;
      break;
    }
    u -= ti;
  }
  const Term& t = terms_[pick];
  Eigen::Vector2d beta;
  if (!t.lobe.sample(beta_of(d_out), rng, beta)) return in;
  in.d_in = down_of(beta);
  if (!(in.d_in.z() < 0)) return in;
  // Density of β_in: P_i h_i(r)/Z_i(θ_out), P_i = T_i(θ_out)/TIS(θ_out); f_i cos θi dω = f_i d²β.
  const double th_in = incidence(in.d_in);
  const double z_in = t.lobe_disk(th_in), z_out = t.lobe_disk(th_out);
  if (!(z_in > 0) || !(z_out > 0)) return in;
  const double p_i = t.total(th_out) / total;
  in.weight = t.total(th_in) * z_out / (z_in * p_i);
  in.term = pick;
  in.valid = in.weight > 0;
  return in;
}

}  // namespace stray::raytrace
