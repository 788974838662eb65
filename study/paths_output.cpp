#include "study/paths_output.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "core/output_file.h"
#include "core/units.h"
#include "geometry/mesh_io.h"
#include "plot/colour.h"

namespace stray::study {

std::array<double, 4> order_rgba(int order) {
  // The plot palette's colour of the same index (BGR 0…255) as linear-ish RGBA.
  const cv::Scalar c = plot::palette_colour(order);
  return {c[2] / 255.0, c[1] / 255.0, c[0] / 255.0, 1.0};
}

namespace {

geometry::Part receiver_disk(double radius_m) {
  geometry::Part disk;
  disk.name = "receiver";
  constexpr int kSides = 64;
  disk.vertices_m.emplace_back(0.0, 0.0, 0.0);
  for (int i = 0; i < kSides; ++i) {
    const double a = 2 * kPi * i / kSides;
    disk.vertices_m.emplace_back(radius_m * std::cos(a), radius_m * std::sin(a), 0.0);
  }
  for (int i = 0; i < kSides; ++i)
    disk.triangles.push_back({0u, static_cast<std::uint32_t>(1 + i), static_cast<std::uint32_t>(1 + (i + 1) % kSides)});
  return disk;
}

}  // namespace

void write_paths_scene(const std::filesystem::path& path, const geometry::Mesh& mesh, double receiver_radius_m,
                       const raytrace::TopPaths& top) {
  geometry::Mesh scene = mesh;
  scene.parts.push_back(receiver_disk(receiver_radius_m));
  std::vector<std::array<double, 4>> rgba(mesh.parts.size(), {0.55, 0.57, 0.62, 0.25});
  rgba.push_back({0.08, 0.08, 0.08, 0.6});
  std::map<int, geometry::LineSet> by_order;
  for (const raytrace::RecordedPath& p : top.paths) {
    geometry::LineSet& set = by_order[p.order];
    set.name = fmt::format("order_{}", p.order);
    set.rgba = order_rgba(p.order);
    for (std::size_t i = 1; i < p.vertices.size(); ++i) set.segments_m.emplace_back(p.vertices[i - 1].point_m, p.vertices[i].point_m);
  }
  std::vector<geometry::LineSet> lines;
  for (auto& [order, set] : by_order) lines.push_back(std::move(set));
  commit_file_atomically(path, [&](const std::string& tmp) {
    geometry::export_scene(scene, rgba, lines, tmp, geometry::LengthUnit::mm);
  });
}

void write_paths_csv(const std::filesystem::path& path, const raytrace::TopPaths& top,
                     const std::vector<std::string>& part_names) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << "path_rank,path,branch,order,vertex,part,x_mm,y_mm,z_mm,pst\n";
    for (std::size_t r = 0; r < top.paths.size(); ++r) {
      const raytrace::RecordedPath& p = top.paths[r];
      for (std::size_t v = 0; v < p.vertices.size(); ++v) {
        const raytrace::PathVertex& x = p.vertices[v];
        const std::string part = x.part >= 0 && static_cast<std::size_t>(x.part) < part_names.size()
                                     ? part_names[static_cast<std::size_t>(x.part)]
                                     : (v == 0 ? "source" : "receiver");
        out << fmt::format("{},{},{},{},{},{},{:.6f},{:.6f},{:.6f},{:.6e}\n", r + 1, p.path, p.branch, p.order, v, part,
                           x.point_m.x() * kMToMm, x.point_m.y() * kMToMm, x.point_m.z() * kMToMm, p.pst);
      }
    }
  });
}

plot::Figure paths_figure(const geometry::Mesh& mesh, const raytrace::TopPaths& top, const raytrace::SourceDirection& direction,
                          double receiver_radius_m) {
  const Eigen::Vector3d u(std::cos(direction.psi_rad), std::sin(direction.psi_rad), 0.0);  // in the cut plane
  const Eigen::Vector3d v(-u.y(), u.x(), 0.0);                                              // its normal
  plot::Figure fig(fmt::format("Top {} paths at θ = {:g}°, ψ = {:g}°: {:.1f} % of PST {:.3g}", top.paths.size(),
                               rad_to_deg(direction.theta_rad), rad_to_deg(direction.psi_rad), 100 * top.top_share(),
                               top.pst));
  plot::Axes& ax = fig.axes();
  ax.x = {"x′ along the source azimuth [mm]"};
  ax.y = {"z along the boresight [mm]"};
  // The baffle's meridional section: every triangle cut by the plane v·p = 0.
  for (const geometry::Part& part : mesh.parts) {
    for (const auto& t : part.triangles) {
      std::vector<cv::Point2d> cut;
      for (int e = 0; e < 3; ++e) {
        const Eigen::Vector3d& a = part.vertices_m[t[e]];
        const Eigen::Vector3d& b = part.vertices_m[t[(e + 1) % 3]];
        const double da = v.dot(a), db = v.dot(b);
        if ((da < 0) == (db < 0) || da == db) continue;
        const Eigen::Vector3d q = a + (da / (da - db)) * (b - a);
        cut.emplace_back(u.dot(q) * kMToMm, q.z() * kMToMm);
      }
      if (cut.size() == 2) {
        plot::Polyline line;
        line.points = cut;
        line.colour = cv::Scalar(120, 120, 120);
        line.line_width_px = 1.0;
        ax.polylines.push_back(std::move(line));
      }
    }
  }
  plot::Polyline disk;
  disk.label = "receiver";
  disk.points = {{-receiver_radius_m * kMToMm, 0.0}, {receiver_radius_m * kMToMm, 0.0}};
  disk.colour = cv::Scalar(20, 20, 20);
  disk.line_width_px = 4.0;
  ax.polylines.push_back(std::move(disk));
  // The incoming segment starts on the source disk, far up: drawn from z_top + 20 % of the height.
  double z_lo = 0.0, z_hi = 0.0;
  for (const geometry::Part& part : mesh.parts)
    for (const Eigen::Vector3d& p : part.vertices_m) z_lo = std::min(z_lo, p.z()), z_hi = std::max(z_hi, p.z());
  const double z_start = z_hi + 0.2 * (z_hi - z_lo);
  std::map<int, bool> labelled;
  // Largest last, so that it is drawn on top.
  for (auto it = top.paths.rbegin(); it != top.paths.rend(); ++it) {
    plot::Polyline line;
    for (std::size_t i = 0; i < it->vertices.size(); ++i) {
      Eigen::Vector3d x = it->vertices[i].point_m;
      if (i == 0 && it->vertices.size() > 1 && x.z() > z_start) {
        const Eigen::Vector3d& next = it->vertices[1].point_m;
        x = next + (z_start - next.z()) / (x.z() - next.z()) * (x - next);
      }
      line.points.emplace_back(u.dot(x) * kMToMm, x.z() * kMToMm);
    }
    line.colour = plot::palette_colour(it->order);
    if (!labelled[it->order]) {
      line.label = fmt::format("{} scatter{}", it->order, it->order == 1 ? "" : "s");
      labelled[it->order] = true;
    }
    ax.polylines.push_back(std::move(line));
  }
  // The axes fitted to everything drawn, 4 % to spare.
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const plot::Polyline& l : ax.polylines)
    for (const cv::Point2d& q : l.points) x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
  if (x1 > x0 && y1 > y0) {
    const double mx = 0.04 * (x1 - x0), my = 0.04 * (y1 - y0);
    ax.x.min = x0 - mx, ax.x.max = x1 + mx, ax.y.min = y0 - my, ax.y.max = y1 + my;
  }
  return fig;
}

}  // namespace stray::study
