#include "raytrace/surface_scatter.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

namespace stray::raytrace {
namespace {

// Below this |field_b_m| the detector is (nearly) conjugate to the surface: directions do not map
// to detector points and the surface is not aimed from.
constexpr double kMinFieldB = 1e-6;  // m

}  // namespace

std::shared_ptr<const SurfaceScatter> SurfaceScatter::parse(std::string_view text, std::string_view context,
                                                            double wavelength_m, const std::filesystem::path& base_dir,
                                                            double index_above, double index_below, bool cemented) {
  if (text == "none") return nullptr;
  if (cemented && without_particles(text) != text)
    throw_input_error("{}: '{}': particles (cl:LEVEL) cannot sit in a cemented interface", context, text);
  auto s = std::make_shared<SurfaceScatter>();
  s->description = std::string(text);
  LensScatter::ParseOptions o;
  o.one_surface = true;
  o.index_step = std::abs(index_below - index_above);
  if (!(o.index_step > 0))
    throw_input_error("{}: the surface joins two media of the same index {:g}: nothing to scatter at", context, index_above);
  s->transmitted = LensScatter::parse(text, context, wavelength_m, base_dir, o);
  o.index_step = 2.0 * index_above;
  s->reflected_above = LensScatter::parse(text, fmt::format("{} (reflected side, in n = {:.4f})", context, index_above),
                                          wavelength_m, base_dir, o);
  o.index_step = 2.0 * index_below;
  s->reflected_below = LensScatter::parse(text, fmt::format("{} (reflected side, in n = {:.4f})", context, index_below),
                                          wavelength_m, base_dir, o);
  return s;
}

std::string SurfaceScatter::without_particles(std::string_view text) {
  std::string out;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t plus = std::min(text.find('+', begin), text.size());
    const std::string_view piece = text.substr(begin, plus - begin);
    if (piece.substr(0, 3) != "cl:") out += (out.empty() ? "" : "+") + std::string(piece);
    begin = plus + 1;
  }
  return out.empty() ? "none" : out;
}

ScatterSide scatter_side(const OpticalSurface& surface, const Eigen::Vector3d& point, const Eigen::Vector3d& d_in,
                         const Eigen::Vector3d& d_out, bool reflected) {
  STRAY_CHECK(surface.scatter != nullptr);
  ScatterSide side;
  const Eigen::Vector3d n = surface.normal_up(point);
  side.model = &surface.scatter->side(reflected, d_in.dot(n) < 0);
  side.frame = Frame::from_normal(d_out.dot(n) < 0 ? n : Eigen::Vector3d(-n));
  const double theta_i = std::acos(std::clamp(std::abs(d_in.dot(n)), 0.0, 1.0));
  side.in = side.model->incident(side.frame.to_local(d_out), theta_i);
  side.specular = std::max(0.0, 1.0 - side.in.tis - side.model->absorbed());
  return side;
}

bool aims_at_field(const OpticalSurface& surface) { return std::abs(surface.field_b_m) > kMinFieldB; }

FieldLink sample_field(const OpticalSurface& surface, const geometry::FocalMask& mask, const Eigen::Vector3d& point,
                       Rng& rng) {
  FieldLink link;
  const Eigen::Vector2d m = mask.sample_uniform(rng.uniform(), rng.uniform());
  if (!aims_at_field(surface)) return link;
  const Eigen::Vector2d u = (m - surface.field_a * point.head<2>()) / surface.field_b_m;
  link.direction = Eigen::Vector3d(u.x(), u.y(), -1.0).normalized();
  const double c = -link.direction.z();
  link.pdf_sr = surface.field_b_m * surface.field_b_m / (mask.area_m2() * c * c * c);
  link.valid = link.pdf_sr > 0 && std::isfinite(link.pdf_sr);
  return link;
}

double field_pdf(const OpticalSurface& surface, const geometry::FocalMask& mask, const Eigen::Vector3d& point,
                 const Eigen::Vector3d& d) {
  if (!aims_at_field(surface) || !(d.z() < 0)) return 0.0;
  const double c = -d.z();
  const Eigen::Vector2d u = d.head<2>() / c;
  const Eigen::Vector2d m = surface.field_a * point.head<2>() + surface.field_b_m * u;
  if (!mask.transmits(m.x(), m.y())) return 0.0;
  return surface.field_b_m * surface.field_b_m / (mask.area_m2() * c * c * c);
}

}  // namespace stray::raytrace
