#include "study/lens_layout_figure.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include "core/units.h"
#include "optics/paraxial.h"
#include "optics/real_ray.h"
#include "plot/colour.h"

namespace stray::study {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The half-height a surface is drawn to: its semi-diameter, else 1.2 × the marginal ray height.
double drawn_semi_diameter_m(const optics::Surface& s, double marginal_height_m) {
  if (s.semi_diameter_m) return *s.semi_diameter_m;
  return 1.2 * std::max(std::abs(marginal_height_m), 1e-4);
}

// The largest r ≤ r_max inside the conic's domain (where the sag is finite).
double drawable_radius_m(const optics::Surface& s, double r_max) {
  if (std::isfinite(s.sag_m(r_max))) return r_max;
  double lo = 0.0, hi = r_max;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::isfinite(s.sag_m(mid)) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

plot::Figure lens_layout_figure(const optics::Prescription& lens, double wavelength_m, double field_edge_rad,
                                int rays_per_fan) {
  const optics::ParaxialResult paraxial = optics::analyse_paraxial(lens, wavelength_m);
  const std::size_t n = lens.surfaces.size();
  plot::Figure fig(fmt::format("{} — meridional section at {:.1f} nm", lens.name.empty() ? lens.source : lens.name,
                               wavelength_m * 1e9));
  plot::Axes& ax = fig.axes();
  ax.x = {"z [mm]"};
  ax.y = {"y [mm]"};
  ax.equal_aspect = true;
  ax.legend = plot::LegendPlace::best;
  const cv::Scalar black(30, 30, 30);

  // Surface profiles, and the edge point of each (z, h) for joining the elements.
  std::vector<double> edge_z(n), edge_h(n);
  for (std::size_t i = 0; i < n; ++i) {
    const optics::Surface& s = lens.surfaces[i];
    const double z0 = lens.vertex_z_m(i);
    const double h = drawable_radius_m(s, drawn_semi_diameter_m(s, paraxial.marginal_heights_m.at(i)));
    plot::Polyline profile;
    profile.colour = black;
    profile.line_width_px = s.material.kind == optics::MaterialKind::mirror ? 3.0 : 1.8;
    constexpr int kSteps = 80;
    for (int k = 0; k <= kSteps; ++k) {
      const double y = -h + 2.0 * h * k / kSteps;
      profile.points.emplace_back(kMToMm * (z0 + s.sag_m(std::abs(y))), kMToMm * y);
    }
    ax.polylines.push_back(std::move(profile));
    edge_z[i] = z0 + s.sag_m(h);
    edge_h[i] = h;
  }
  // Element edges: from surface i to i + 1 through glass, a flat out to the larger height, then the rim.
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (lens.surfaces[i].material.kind != optics::MaterialKind::glass) continue;
    const double h = std::max(edge_h[i], edge_h[i + 1]);
    for (double sign : {1.0, -1.0}) {
      plot::Polyline rim;
      rim.colour = black;
      rim.points = {{kMToMm * edge_z[i], sign * kMToMm * edge_h[i]},
                    {kMToMm * edge_z[i], sign * kMToMm * h},
                    {kMToMm * edge_z[i + 1], sign * kMToMm * h},
                    {kMToMm * edge_z[i + 1], sign * kMToMm * edge_h[i + 1]}};
      ax.polylines.push_back(std::move(rim));
    }
  }

  // Ray fans across the meridional pupil diameter, traced to the paraxial image plane.
  const double image_z = paraxial.paraxial_image_z_m;
  const double pupil_r = 0.5 * paraxial.entrance_pupil_diameter_m;
  // Start the drawn rays a little in front of the first vertex (the trace itself starts further out).
  const double z_draw_start = std::min(0.0, paraxial.entrance_pupil_z_m) - 0.15 * std::max(std::abs(paraxial.total_track_m), 1e-3);
  double image_half_height = 0.0;
  rays_per_fan = std::max(rays_per_fan, 2);
  const std::vector<std::pair<double, std::string>> fans = {
      {0.0, "on axis"}, {field_edge_rad, fmt::format("field edge {:.2f}°", rad_to_deg(field_edge_rad))}};
  for (std::size_t f = 0; f < fans.size(); ++f) {
    const double theta = fans[f].first;
    const Eigen::Vector3d d(0.0, std::sin(theta), std::cos(theta));
    std::vector<double> xs, ys;
    for (int k = 0; k < rays_per_fan; ++k) {
      const double y_pupil = pupil_r * 0.999 * (-1.0 + 2.0 * k / (rays_per_fan - 1));
      const Eigen::Vector3d origin =
          optics::collimated_ray_origin(lens, theta, 0.0, y_pupil, paraxial.entrance_pupil_z_m);
      std::vector<Eigen::Vector3d> path;
      const optics::RealRayResult ray = optics::trace_real_ray(lens, wavelength_m, origin, d, image_z, &path);
      if (path.empty()) continue;
      // Move the first point forward to the drawing start.
      Eigen::Vector3d start = path.front();
      if (path.size() > 1 && start.z() < z_draw_start) start += (z_draw_start - start.z()) / d.z() * d;
      path.front() = start;
      for (const Eigen::Vector3d& p : path) xs.push_back(kMToMm * p.z()), ys.push_back(kMToMm * p.y());
      xs.push_back(kNaN), ys.push_back(kNaN);  // lift the pen between rays
      if (ray.fate == optics::RayFate::arrived) image_half_height = std::max(image_half_height, std::abs(ray.position_m.y()));
    }
    plot::Series& s = ax.add_series(fans[f].second, xs, ys);
    s.colour = plot::palette_colour(static_cast<int>(f));
    s.line_width_px = 1.2;
  }

  // The image plane (the lens's), and the paraxial focus when it is elsewhere.
  double h_image = std::max(image_half_height * 1.2, 0.05 * pupil_r);
  plot::Polyline image_plane;
  image_plane.label = "image plane";
  image_plane.colour = cv::Scalar(120, 120, 120);
  image_plane.line_width_px = 2.0;
  const double z_image_plane = lens.image_plane_z_m();
  image_plane.points = {{kMToMm * z_image_plane, -kMToMm * h_image}, {kMToMm * z_image_plane, kMToMm * h_image}};
  ax.polylines.push_back(std::move(image_plane));
  if (std::abs(z_image_plane - image_z) > 1e-6 && std::isfinite(image_z)) {
    plot::Polyline focus;
    focus.label = "paraxial focus";
    focus.colour = cv::Scalar(120, 120, 120);
    focus.line = plot::LineStyle::dashed;
    focus.points = {{kMToMm * image_z, -kMToMm * h_image}, {kMToMm * image_z, kMToMm * h_image}};
    ax.polylines.push_back(std::move(focus));
  }
  // The optical axis.
  plot::Polyline axis;
  axis.colour = cv::Scalar(160, 160, 160);
  axis.line = plot::LineStyle::dotted;
  axis.line_width_px = 1.0;
  axis.points = {{kMToMm * z_draw_start, 0.0}, {kMToMm * std::max(z_image_plane, image_z), 0.0}};
  ax.polylines.push_back(std::move(axis));
  return fig;
}

}  // namespace stray::study
