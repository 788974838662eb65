#pragma once
// A traced PST curve as the user reads it, the same from `stray pst`, `stray run` and the sweep:
// the CSV of docs/cli.md (theta_deg,psi_deg,pst,pst_err,direct,scattered,order1,order2,order3plus),
// the JSON points (with 1σ errors, by order, by part, truncated fraction; on the focal receiver by
// mechanism: direct, baffle, optics_scatter, ghost), and the breakdown plot
// (total with error bars, direct, scattered, orders 1, 2, 3+) at one azimuth.
#include <string>

#include <nlohmann/json.hpp>

#include "plot/presets.h"
#include "raytrace/pst_problem.h"

namespace stray::study {

std::string pst_csv(const raytrace::PstCurve& curve);
nlohmann::json pst_points_json(const raytrace::PstCurve& curve);
// Sum of by_order[k] for from ≤ k < to (orders beyond the tally are zero).
double order_sum(const raytrace::PstPoint& point, std::size_t from, std::size_t to);
// One curve at azimuth psi_deg: the total PST (or its scattered part) with its 1σ bars.
plot::PstPlotCurve pst_plot_curve(const raytrace::PstCurve& curve, double psi_deg, const std::string& label,
                                  bool scattered = false, plot::LineStyle line = plot::LineStyle::solid,
                                  plot::Marker marker = plot::Marker::none);
// The curves at azimuth psi_deg; the caller adds the field edge / exclusion markers.
plot::PstPlot pst_breakdown_plot(const raytrace::PstCurve& curve, double psi_deg, std::string title);

}  // namespace stray::study
