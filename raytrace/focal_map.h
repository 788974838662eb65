#pragma once
// Focal-plane irradiance map of a collimated source at (θ, ψ), or of a mixture of collimated
// sources such as the Earth (issue 7): the forward estimator
// with next-event estimation (raytrace/forward_estimator.h) run on an ideal lens of the problem's
// clear radius and focal length whose detector is the map's rectangle (the mask of the problem's
// receiver is replaced: NEE then samples the whole map, so scattered light is mapped everywhere,
// not only inside the slits). Every score lands at receiver.landing_point_m(d), d the direction in
// which that light crosses the lens: the path's own segment for direct light and specular chains
// (and MIS-weighted BSDF crossings), the connection ray for an NEE score.
//
// Calibration, for E_in = 1 W/m² on a plane normal to the source direction: a path of score s
// (PST units, raytrace/pst_tally.h) carries s·A_map/N watts (N paths, A_map = width·height), which
// is added to its pixel as s·A_map/(N·A_pixel) W/m². So each pixel is the focal irradiance per
// unit entrance irradiance (a local PST), and Σ E·A_pixel = pst.pst.mean·A_map = the power landing
// on the map, to rounding. pst is bit-identical to estimate_forward of the same receiver and seed
// (stream = angle index 0). Rasters are accumulated per chunk of blocks (the chunking depends only
// on N) and merged in chunk order: bit-identical for any thread count.
//
// The mixture map (estimate_focal_map_mixture) runs the same per-path core and binning on the
// paths of estimate_forward_mixture (raytrace/forward_estimator.h): scores are then in units of
// Σ w·PST, so with weights E_n,k in W/m² (albedo/earth_source.h) a path of score s carries
// s·A_map/N W and each pixel is the real focal irradiance in W/m²; Σ E·A_pixel = pst.pst.mean·A_map,
// and pst is bit-identical to estimate_forward_mixture on the map-rectangle receiver.
#include <cstdint>
#include <span>
#include <vector>

#include "raytrace/pst_problem.h"

namespace stray::raytrace {

struct FocalMapSpec {
  int cols = 256, rows = 256;              // pixels
  double width_m = 0.02, height_m = 0.02;  // physical size, centred on the boresight image point
};

struct FocalMapResult {
  FocalMapSpec spec;
  double focal_length_m = 0.0;
  // Row-major, rows × cols; row 0 at +y (top), column 0 at −x (left), as plot/raster.h.
  std::vector<double> irradiance_w_m2;      // collimated: for E_in = 1 W/m²; mixture: W/m²
  double direct_power_w = 0.0;              // landing on the map, order 0 (collimated: E_in = 1 W/m²)
  double scattered_power_w = 0.0;           // landing on the map, orders ≥ 1
  PstPoint pst;                             // mean irradiance over the map rectangle (/ E_in when collimated)

  double pixel_area_m2() const { return spec.width_m / spec.cols * spec.height_m / spec.rows; }
  double at(int row, int col) const { return irradiance_w_m2[static_cast<std::size_t>(row) * spec.cols + col]; }
  double integral_w() const;  // Σ E·A_pixel
};

// `problem.receiver` must be a focal receiver (its radius and focal length are used); options as
// estimate_forward (paths_per_angle, max_order, seed, roulette, MIS, progress).
FocalMapResult estimate_focal_map(const PstProblem& problem, const SourceDirection& direction,
                                  const PstOptions& options, const FocalMapSpec& spec);

// The map of Σ_k w_k·(collimated source s_k) (weights ≥ 0, W > 0; e.g. the Earth cells' E_n,k in
// W/m²), traced as estimate_forward_mixture; pst has theta_deg = psi_deg = 0.
FocalMapResult estimate_focal_map_mixture(const PstProblem& problem, std::span<const SourceDirection> directions,
                                          std::span<const double> weights, const PstOptions& options,
                                          const FocalMapSpec& spec);

}  // namespace stray::raytrace
