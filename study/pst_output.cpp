#include "study/pst_output.h"

#include <algorithm>
#include <utility>

#include <fmt/format.h>

namespace stray::study {

double order_sum(const raytrace::PstPoint& p, std::size_t from, std::size_t to) {
  double s = 0;
  for (std::size_t k = from; k < std::min(to, p.by_order.size()); ++k) s += p.by_order[k];
  return s;
}

std::string pst_csv(const raytrace::PstCurve& curve) {
  std::string text = "theta_deg,psi_deg,pst,pst_err,direct,scattered,order1,order2,order3plus\n";
  for (const auto& p : curve.points)
    text += fmt::format("{},{},{:.9g},{:.4g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", p.theta_deg, p.psi_deg, p.pst.mean,
                        p.pst.std_error, p.direct.mean, p.scattered.mean, order_sum(p, 1, 2), order_sum(p, 2, 3),
                        order_sum(p, 3, p.by_order.size()));
  return text;
}

nlohmann::json pst_points_json(const raytrace::PstCurve& curve) {
  nlohmann::json points = nlohmann::json::array();
  for (const auto& p : curve.points) {
    nlohmann::json by_part = nlohmann::json::object();
    for (const auto& [name, value] : p.by_part) by_part[name] = value;
    points.push_back({{"theta_deg", p.theta_deg},
                      {"psi_deg", p.psi_deg},
                      {"pst", p.pst.mean},
                      {"pst_err", p.pst.std_error},
                      {"rel_err", p.pst.rel_error()},
                      {"direct", p.direct.mean},
                      {"direct_err", p.direct.std_error},
                      {"scattered", p.scattered.mean},
                      {"scattered_err", p.scattered.std_error},
                      {"by_order", p.by_order},
                      {"by_part", by_part},
                      {"truncated_fraction", p.truncated_fraction}});
    if (curve.receiver == "focal") {
      nlohmann::json mechanisms = nlohmann::json::object();
      for (std::size_t k = 0; k < raytrace::kMechanismNames.size(); ++k) mechanisms[raytrace::kMechanismNames[k]] = p.by_mechanism[k];
      points.back()["by_mechanism"] = mechanisms;
    }
  }
  return points;
}

plot::PstPlotCurve pst_plot_curve(const raytrace::PstCurve& curve, double psi_deg, const std::string& label,
                                  bool scattered, plot::LineStyle line, plot::Marker marker) {
  plot::PstPlotCurve out;
  out.label = label;
  out.line = line;
  out.marker = marker;
  for (const auto& p : curve.points) {
    if (p.psi_deg != psi_deg) continue;
    out.theta_deg.push_back(p.theta_deg);
    out.pst.push_back(scattered ? p.scattered.mean : p.pst.mean);
    out.pst_err.push_back(scattered ? p.scattered.std_error : p.pst.std_error);
  }
  return out;
}

plot::PstPlot pst_breakdown_plot(const raytrace::PstCurve& curve, double psi_deg, std::string title) {
  plot::PstPlot plot;
  plot.title = std::move(title);
  using P = raytrace::PstPoint;
  using Value = double (*)(const P&);
  auto add = [&](std::string label, plot::LineStyle line, plot::Marker marker, Value value, Value error) {
    plot::PstPlotCurve c;
    c.label = std::move(label);
    c.line = line;
    c.marker = marker;
    for (const auto& p : curve.points) {
      if (p.psi_deg != psi_deg) continue;
      c.theta_deg.push_back(p.theta_deg);
      c.pst.push_back(value(p));
      if (error) c.pst_err.push_back(error(p));
    }
    plot.curves.push_back(std::move(c));
  };
  add("total (1σ)", plot::LineStyle::solid, plot::Marker::circle, [](const P& p) { return p.pst.mean; },
      [](const P& p) { return p.pst.std_error; });
  add("direct", plot::LineStyle::dashed, plot::Marker::none, [](const P& p) { return p.direct.mean; },
      [](const P& p) { return p.direct.std_error; });
  add("scattered", plot::LineStyle::dashed, plot::Marker::square, [](const P& p) { return p.scattered.mean; },
      [](const P& p) { return p.scattered.std_error; });
  add("order 1", plot::LineStyle::dotted, plot::Marker::none, [](const P& p) { return order_sum(p, 1, 2); }, nullptr);
  add("order 2", plot::LineStyle::dotted, plot::Marker::none, [](const P& p) { return order_sum(p, 2, 3); }, nullptr);
  add("order 3+", plot::LineStyle::dotted, plot::Marker::none,
      [](const P& p) { return order_sum(p, 3, p.by_order.size()); }, nullptr);
  return plot;
}

}  // namespace stray::study
