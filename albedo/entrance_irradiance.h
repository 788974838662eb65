#pragma once
// The Earth-albedo irradiance at the baffle entrance (docs/model.md §2):
//
//   E_G = Σ_cells L cos θ_a cos θ_e dA / r_s²,   E_n = Σ_cells L cos θ_e dA / r_s²,
//   L = ρ E_s max(0, n_e·ŝ) / π,
//
// over Ω1 ∩ Ω2 ∩ Ω3 (in front of the entrance plane, visible from G, sunlit), optionally cut to
// cells within `fov_half_rad` of the boresight.
//
// Integration grid: the visible cap only, in a frame whose pole is the sub-satellite point.
// Rows of colatitude c from 0 to the cap edge c_max = acos(R/(R+H)) (= 90° − α) with
// n_rows = ceil(c_max/step) rows of equal height; each row split into equal azimuth cells,
// n_az = max(4, ceil(2π sin c_mid / step)), so cells are about step × step on the ground. A cell's
// area is exact, R² (cos c0 − cos c1) Δa; the integrand is taken at the azimuth centre and at the
// two Gauss–Legendre points in u = cos c of the row (dA = R² du da, so this is exact for cubics in
// u), each carrying half the cell area: a smooth radial profile converges as O(step⁴), the kinks
// at the terminator and the entrance plane as O(step²). ρ is looked up, per quadrature point, in
// the cell of the (coarser) map holding it.
// Rows are processed in fixed blocks (TBB) and the block sums are added in block order, so the
// result does not depend on the thread count.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "albedo/albedo_scene.h"
#include "albedo/reflectance_grid.h"

namespace stray::albedo {

struct IntegrationOptions {
  double step_rad = 0.2 * 3.14159265358979323846 / 180.0;   // fine grid step
  double fov_half_rad = 3.14159265358979323846 / 2.0;       // field cut about the boresight
  bool spectrum = false;                                    // fill the (θ, ψ) spectrum
  double theta_bin_rad = 0.25 * 3.14159265358979323846 / 180.0;
  int psi_bins = 1;
  // Test hook: every visible cell radiates this radiance (W/m²/sr), no Sun term (Ω3 dropped).
  std::optional<double> uniform_radiance_w_m2_sr;
  // Cap half-angle override (radians) for area tests, e.g. π for the whole sphere; default c_max.
  std::optional<double> cap_half_angle_rad;
};

// Off-axis spectrum: bin (t, p) covers θ ∈ [t·Δθ, (t+1)·Δθ), ψ ∈ [p·2π/P, (p+1)·2π/P).
struct AlbedoSpectrum {
  double theta_bin_rad = 0.0;
  int theta_bins = 0;
  int psi_bins = 1;
  std::vector<double> entrance_w_m2;  // E_G per bin (cos θ_a weighted)
  std::vector<double> normal_w_m2;    // E_n per bin (no cos θ_a)
  std::size_t index(int t, int p) const { return static_cast<std::size_t>(t) * psi_bins + p; }
  double theta_centre_rad(int t) const { return (t + 0.5) * theta_bin_rad; }
  double psi_centre_rad(int p) const;
};

struct AlbedoResult {
  double entrance_irradiance_w_m2 = 0.0;  // E_G
  double normal_irradiance_w_m2 = 0.0;    // Σ E_n
  double cap_area_m2 = 0.0;               // Σ dA over the integration cap (Ω2)
  double contributing_area_m2 = 0.0;      // Σ dA over Ω1 ∩ Ω2 ∩ Ω3 (and the field cut)
  std::size_t cells = 0;                  // fine cells in the cap
  std::size_t contributing_cells = 0;     // quadrature points (2 per cell) in Ω1 ∩ Ω2 ∩ Ω3
  double min_off_axis_rad = 0.0;          // smallest θ_a of a contributing cell (π/2 if none)
  AlbedoSpectrum spectrum;                // filled when options.spectrum
};

// Cap half-angle c_max = acos(R/(R+H)) of the Earth visible from G.
double visible_cap_half_angle_rad(double earth_radius_m, double distance_m);
// Closed form of the visible cap area, 2πR²(1 − R/(R+H)).
double visible_cap_area_m2(double earth_radius_m, double distance_m);

AlbedoResult entrance_irradiance(const AlbedoScene& scene, const ReflectanceGrid& grid,
                                 const IntegrationOptions& options = {});

// A sunlit, visible fine cell seen from G, for sources that sample the Earth by contribution
// (the direct ray-traced Earth): everything in frame F, SI.
struct EarthCell {
  Eigen::Vector3d position_m;
  Eigen::Vector3d normal;
  double radiance_w_m2_sr = 0.0;   // L
  double area_m2 = 0.0;            // dA
  double normal_irradiance_w_m2 = 0.0;  // L cos θ_e dA / r_s²: the cell's share of E_n
  double off_axis_rad = 0.0;       // θ_a
  double psi_rad = 0.0;            // ψ
};
// Every quadrature point of Ω1 ∩ Ω2 ∩ Ω3 (and the field cut) as a cell of half the fine cell's area,
// in the integration order.
std::vector<EarthCell> sunlit_visible_cells(const AlbedoScene& scene, const ReflectanceGrid& grid,
                                            const IntegrationOptions& options = {});

}  // namespace stray::albedo
