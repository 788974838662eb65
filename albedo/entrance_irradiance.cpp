#include "albedo/entrance_irradiance.h"

#include <algorithm>
#include <cmath>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include "core/error.h"
#include "core/interrupt.h"
#include "core/units.h"

namespace stray::albedo {
namespace {

constexpr int kRowsPerBlock = 8;  // fixed blocks: the reduction order never depends on threads

// The integration frame: e3 towards the sub-satellite point, e1 along the boresight's component
// perpendicular to e3 (any perpendicular when the boresight is vertical), e2 = e3 × e1. Vectors
// below are in (e1, e2, e3) coordinates.
struct CapFrame {
  double radius_m = 0, distance_m = 0, cap_rad = 0, row_height_rad = 0, step_rad = 0;
  int rows = 0;
  Eigen::Matrix3d frame_from_cap;  // columns e1, e2, e3 in frame F
  Eigen::Matrix3d map_from_cap;    // Earth-fixed from cap coordinates
  Eigen::Vector3d sun, bore, x_ref, y_ref;
};

CapFrame make_cap_frame(const AlbedoScene& scene, const IntegrationOptions& o) {
  scene.validate("albedo case");
  if (!(o.step_rad > 0.0) || o.step_rad > deg_to_rad(10.0))
    throw_input_error("--step-deg: the integration step must be in (0, 10] degrees, got {}", rad_to_deg(o.step_rad));
  if (!(o.fov_half_rad > 0.0) || o.fov_half_rad > kPi)
    throw_input_error("--fov-deg: the field half-angle must be in (0, 180] degrees, got {}", rad_to_deg(o.fov_half_rad));
  CapFrame f;
  f.radius_m = scene.earth_radius_m;
  f.distance_m = scene.satellite_m.norm();
  f.step_rad = o.step_rad;
  f.cap_rad = o.cap_half_angle_rad ? *o.cap_half_angle_rad : visible_cap_half_angle_rad(f.radius_m, f.distance_m);
  f.rows = std::max(1, static_cast<int>(std::ceil(f.cap_rad / o.step_rad - 1e-9)));
  f.row_height_rad = f.cap_rad / f.rows;
  const Eigen::Vector3d e3 = scene.satellite_m / f.distance_m;
  Eigen::Vector3d e1 = scene.boresight - scene.boresight.dot(e3) * e3;
  if (e1.norm() < 1e-9) e1 = default_psi_reference(scene.satellite_m, scene.boresight);
  e1.normalize();
  const Eigen::Vector3d e2 = e3.cross(e1);
  f.frame_from_cap.col(0) = e1;
  f.frame_from_cap.col(1) = e2;
  f.frame_from_cap.col(2) = e3;
  const Eigen::Matrix3d cap_from_frame = f.frame_from_cap.transpose();
  f.map_from_cap = scene.earth_from_frame * f.frame_from_cap;
  f.sun = cap_from_frame * scene.sun_dir;
  f.bore = cap_from_frame * scene.boresight;
  f.x_ref = cap_from_frame * scene.psi_reference;
  f.y_ref = f.bore.cross(f.x_ref);
  return f;
}

int azimuth_cells(double sin_c, double step_rad) {
  return std::max(4, static_cast<int>(std::ceil(2.0 * kPi * sin_c / step_rad - 1e-9)));
}

// One fine cell that contributes, handed to the visitor.
struct CellSample {
  int row, column;
  double sin_c, cos_c, sin_a, cos_a_az;  // cell centre (colatitude c, azimuth a)
  double radiance;                       // L, W/m²/sr
  double cos_theta_a;                    // off-axis cosine
  double geometry;                       // cos θ_e dA / r_s², sr
  double area_m2;
  double dx, dy, dz, r;                  // P − G in cap coordinates, |P − G|
};

// Walks rows [row_begin, row_end) and calls visit(CellSample) for every cell of Ω1 ∩ Ω2 ∩ Ω3
// within the field cut.
template <class Visit>
void walk_cells(const CapFrame& f, const ReflectanceGrid& grid, const IntegrationOptions& o, double solar_w_m2,
                int row_begin, int row_end, Visit&& visit) {
  const double R = f.radius_m, D = f.distance_m;
  const double cos_min = o.fov_half_rad >= kPi / 2 ? 0.0 : std::cos(o.fov_half_rad);
  const bool uniform = o.uniform_radiance_w_m2_sr.has_value();
  const bool constant_rho = grid.is_constant();
  const double rho_constant = constant_rho ? grid.value(0, 0) : 0.0;
  const double sun_scale = solar_w_m2 / kPi;
  const Eigen::Matrix3d& m = f.map_from_cap;
  const double gauss = 0.5 / std::sqrt(3.0);
  for (int i = row_begin; i < row_end; ++i) {
    const double c0 = i * f.row_height_rad, c1 = (i + 1) * f.row_height_rad;
    const double u0 = std::cos(c0), u1 = std::cos(c1);  // u = cos c, u0 > u1
    const int n_az = azimuth_cells(std::sin(0.5 * (c0 + c1)), f.step_rad);
    const double da = 2.0 * kPi / n_az;
    const double area = R * R * (u0 - u1) * 0.5 * da;  // each of the two Gauss points carries half
    for (int node = 0; node < 2; ++node) {
    const double cc = 0.5 * (u0 + u1) + (node == 0 ? gauss : -gauss) * (u0 - u1);
    const double sc = std::sqrt(std::max(0.0, 1.0 - cc * cc));
    const double r2 = R * R + D * D - 2.0 * R * D * cc;
    const double r = std::sqrt(r2);
    const double cos_e = (D * cc - R) / r;  // n_e · (G − P)/|G − P|
    if (cos_e <= 0.0) continue;             // beyond the horizon (only with a cap override)
    const double geometry = cos_e * area / r2;
    const double dz = R * cc - D;
    const double sun_z = f.sun.z() * cc, bore_z = f.bore.z() * dz;
    for (int j = 0; j < n_az; ++j) {
      const double a = (j + 0.5) * da;
      const double ca = std::cos(a), sa = std::sin(a);
      const double mu_sun = sc * (f.sun.x() * ca + f.sun.y() * sa) + sun_z;
      if (!uniform && mu_sun <= 0.0) continue;  // Ω3: sunlit
      const double dx = R * sc * ca, dy = R * sc * sa;
      const double cos_theta_a = (f.bore.x() * dx + f.bore.y() * dy + bore_z) / r;
      if (cos_theta_a <= cos_min) continue;  // Ω1 and the field cut
      double radiance;
      if (uniform) {
        radiance = *o.uniform_radiance_w_m2_sr;
      } else {
        double rho = rho_constant;
        if (!constant_rho) {
          const double nx = sc * ca, ny = sc * sa;
          rho = grid.at_direction(m(0, 0) * nx + m(0, 1) * ny + m(0, 2) * cc,
                                  m(1, 0) * nx + m(1, 1) * ny + m(1, 2) * cc,
                                  m(2, 0) * nx + m(2, 1) * ny + m(2, 2) * cc);
        }
        radiance = rho * sun_scale * mu_sun;
      }
      visit(CellSample{i, j, sc, cc, sa, ca, radiance, cos_theta_a, geometry, area, dx, dy, dz, r});
    }
    }
  }
}

struct Partial {
  double entrance = 0, normal = 0, area = 0, max_cos = -1;
  std::size_t cells = 0;
  std::vector<double> spec_entrance, spec_normal;
};

double psi_of(const CapFrame& f, const CellSample& s) {
  const double x = f.x_ref.x() * s.dx + f.x_ref.y() * s.dy + f.x_ref.z() * s.dz;
  const double y = f.y_ref.x() * s.dx + f.y_ref.y() * s.dy + f.y_ref.z() * s.dz;
  double psi = std::atan2(y, x);
  if (psi < 0) psi += 2 * kPi;
  return psi;
}

}  // namespace

double AlbedoSpectrum::psi_centre_rad(int p) const { return (p + 0.5) * 2.0 * kPi / psi_bins; }

double visible_cap_half_angle_rad(double earth_radius_m, double distance_m) {
  return std::acos(earth_radius_m / distance_m);
}

double visible_cap_area_m2(double earth_radius_m, double distance_m) {
  return 2.0 * kPi * earth_radius_m * earth_radius_m * (1.0 - earth_radius_m / distance_m);
}

AlbedoResult entrance_irradiance(const AlbedoScene& scene, const ReflectanceGrid& grid,
                                 const IntegrationOptions& o) {
  const CapFrame f = make_cap_frame(scene, o);
  AlbedoResult result;
  if (o.spectrum) {
    if (!(o.theta_bin_rad > 0.0)) throw_input_error("--bin-deg: the spectrum bin must be positive");
    if (o.psi_bins < 1 || o.psi_bins > 3600) throw_input_error("--psi-bins: must be 1..3600, got {}", o.psi_bins);
    result.spectrum.theta_bin_rad = o.theta_bin_rad;
    result.spectrum.theta_bins = static_cast<int>(std::ceil(kPi / o.theta_bin_rad - 1e-9));
    result.spectrum.psi_bins = o.psi_bins;
  }
  const std::size_t n_spec = static_cast<std::size_t>(result.spectrum.theta_bins) * result.spectrum.psi_bins;
  // The Earth's disk spans θ ∈ [β − α, β + α] (β the nadir angle of the boresight, sin α = R/D):
  // blocks keep only those bins (plus one either side for rounding).
  int t_lo = 0, t_hi = std::max(0, result.spectrum.theta_bins - 1);
  if (o.spectrum && !o.cap_half_angle_rad) {
    const double beta = std::acos(std::clamp(-f.bore.z(), -1.0, 1.0));
    const double alpha = std::asin(f.radius_m / f.distance_m);
    t_lo = std::max(0, static_cast<int>((beta - alpha) / o.theta_bin_rad) - 1);
    t_hi = std::min(t_hi, static_cast<int>(std::min(beta + alpha, o.fov_half_rad) / o.theta_bin_rad) + 1);
    t_hi = std::max(t_hi, t_lo);
  }
  const std::size_t n_block_spec = static_cast<std::size_t>(t_hi - t_lo + 1) * result.spectrum.psi_bins;
  const int blocks = (f.rows + kRowsPerBlock - 1) / kRowsPerBlock;
  std::vector<Partial> partial(static_cast<std::size_t>(blocks));
  tbb::parallel_for(tbb::blocked_range<int>(0, blocks, 1), [&](const tbb::blocked_range<int>& range) {
    for (int b = range.begin(); b != range.end(); ++b) {
      throw_if_stopped();  // Ctrl-C (core/interrupt.h)
      Partial& p = partial[static_cast<std::size_t>(b)];
      if (o.spectrum) p.spec_entrance.assign(n_block_spec, 0.0), p.spec_normal.assign(n_block_spec, 0.0);
      const int r0 = b * kRowsPerBlock, r1 = std::min(f.rows, r0 + kRowsPerBlock);
      walk_cells(f, grid, o, scene.solar_irradiance_w_m2, r0, r1, [&](const CellSample& s) {
        const double en = s.radiance * s.geometry;
        const double eg = en * s.cos_theta_a;
        p.normal += en;
        p.entrance += eg;
        p.area += s.area_m2;
        p.max_cos = std::max(p.max_cos, s.cos_theta_a);
        ++p.cells;
        if (o.spectrum) {
          const double theta = std::acos(std::min(1.0, s.cos_theta_a));
          const int t = std::clamp(static_cast<int>(theta / o.theta_bin_rad), t_lo, t_hi) - t_lo;
          int q = 0;
          if (o.psi_bins > 1)
            q = std::min(o.psi_bins - 1, static_cast<int>(psi_of(f, s) / (2 * kPi) * o.psi_bins));
          const std::size_t k = result.spectrum.index(t, q);
          p.spec_entrance[k] += eg;
          p.spec_normal[k] += en;
        }
      });
    }
  });
  if (o.spectrum) result.spectrum.entrance_w_m2.assign(n_spec, 0.0), result.spectrum.normal_w_m2.assign(n_spec, 0.0);
  double max_cos = -1.0;
  for (const Partial& p : partial) {  // block order: deterministic
    result.entrance_irradiance_w_m2 += p.entrance;
    result.normal_irradiance_w_m2 += p.normal;
    result.contributing_area_m2 += p.area;
    result.contributing_cells += p.cells;
    max_cos = std::max(max_cos, p.max_cos);
    const std::size_t offset = static_cast<std::size_t>(t_lo) * result.spectrum.psi_bins;
    for (std::size_t k = 0; k < p.spec_entrance.size(); ++k) {
      result.spectrum.entrance_w_m2[offset + k] += p.spec_entrance[k];
      result.spectrum.normal_w_m2[offset + k] += p.spec_normal[k];
    }
  }
  result.min_off_axis_rad = max_cos > 0 ? std::acos(std::min(1.0, max_cos)) : kPi / 2;
  // Cap statistics from the same rows (exact cell areas).
  const double R = f.radius_m;
  for (int i = 0; i < f.rows; ++i) {
    const double c0 = i * f.row_height_rad, c1 = (i + 1) * f.row_height_rad;
    const int n_az = azimuth_cells(std::sin(0.5 * (c0 + c1)), f.step_rad);
    const double da = 2.0 * kPi / n_az;
    for (int j = 0; j < n_az; ++j) result.cap_area_m2 += R * R * (std::cos(c0) - std::cos(c1)) * da;
    result.cells += static_cast<std::size_t>(n_az);
  }
  return result;
}

std::vector<EarthCell> sunlit_visible_cells(const AlbedoScene& scene, const ReflectanceGrid& grid,
                                            const IntegrationOptions& o) {
  const CapFrame f = make_cap_frame(scene, o);
  std::vector<EarthCell> cells;
  const double R = f.radius_m;
  // Bounded (issue 18, docs/cli.md "Size limits"): a fine step over a wide cap (a high orbit looking
  // down) makes ~1/step² cells of 80 bytes; 0.01° at GEO took 23 GB before std::bad_alloc.
  constexpr std::size_t kMaxSourceCells = 20'000'000;
  walk_cells(f, grid, o, scene.solar_irradiance_w_m2, 0, f.rows, [&](const CellSample& s) {
    if (cells.size() >= kMaxSourceCells)
      throw_input_error("earth.step_deg (--step-deg): the Earth source of this albedo case holds more than {} cells "
                        "at a {:g}° step over a {:.1f}° cap; use a coarser step",
                        kMaxSourceCells, rad_to_deg(f.step_rad), rad_to_deg(f.cap_rad));
    EarthCell c;
    const Eigen::Vector3d n_cap(s.sin_c * s.cos_a_az, s.sin_c * s.sin_a, s.cos_c);
    c.normal = f.frame_from_cap * n_cap;
    c.position_m = R * c.normal;
    c.radiance_w_m2_sr = s.radiance;
    c.area_m2 = s.area_m2;
    c.normal_irradiance_w_m2 = s.radiance * s.geometry;
    c.off_axis_rad = std::acos(std::min(1.0, s.cos_theta_a));
    c.psi_rad = psi_of(f, s);
    cells.push_back(c);
  });
  return cells;
}

}  // namespace stray::albedo
