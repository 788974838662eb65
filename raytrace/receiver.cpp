#include "raytrace/receiver.h"

#include <cmath>

#include "core/error.h"
#include "core/units.h"

namespace stray::raytrace {

Receiver Receiver::exit_aperture(double radius_m) {
  if (!(radius_m > 0 && std::isfinite(radius_m)))
    throw_input_error("--aperture-radius-mm: must be positive and finite (got {} mm)", radius_m * kMToMm);
  Receiver r;
  r.kind_ = Kind::exit;
  r.radius_m_ = radius_m;
  return r;
}

Receiver Receiver::focal_plane(double radius_m, double focal_length_m, const geometry::FocalMask& mask) {
  Receiver r = exit_aperture(radius_m);
  if (!(focal_length_m > 0 && std::isfinite(focal_length_m)))
    throw_input_error("--focal-length-mm: must be positive and finite (got {} mm)", focal_length_m * kMToMm);
  r.kind_ = Kind::focal;
  r.focal_length_m_ = focal_length_m;
  r.mask_ = mask;
  return r;
}

Receiver Receiver::traced_lens(double radius_m, double efl_m, const geometry::FocalMask& mask, const LensGeometry& lens) {
  Receiver r = focal_plane(radius_m, efl_m, mask);
  STRAY_CHECK(lens.detector_z_m < lens.inner_top_z_m);
  r.kind_ = Kind::lens;
  r.lens_ = lens;
  return r;
}

Receiver Receiver::with_lens_scatter(std::shared_ptr<const LensScatter> scatter) const {
  STRAY_CHECK(kind_ == Kind::focal || !scatter || scatter->empty());
  Receiver r = *this;
  r.scatter_ = std::move(scatter);
  return r;
}

Receiver Receiver::with_mask(const geometry::FocalMask& mask) const {
  STRAY_CHECK(kind_ != Kind::exit);
  Receiver r = *this;
  r.mask_ = mask;
  return r;
}

double Receiver::averaging_area_m2() const {
  return kind_ == Kind::exit ? kPi * radius_m_ * radius_m_ : mask_.area_m2();
}

Receiver::Crossing Receiver::cross(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double tmax_m) const {
  Crossing c;
  if (!(d.z() < 0) || !(o.z() > 0)) return c;
  const double t = o.z() / (-d.z());
  if (!(t < tmax_m)) return c;
  const double x = o.x() + t * d.x(), y = o.y() + t * d.y();
  if (x * x + y * y > radius_m_ * radius_m_) return c;
  c.through_aperture = true;
  if (kind_ != Kind::focal) {
    c.detected = true;
  } else {
    const Eigen::Vector2d m = landing_point_m(d);
    c.detected = mask_.transmits(m.x(), m.y());
  }
  return c;
}

Receiver::Connection Receiver::sample_connection(const Eigen::Vector3d& p, Rng& rng) const {
  STRAY_CHECK(kind_ != Kind::lens);  // the traced lens has its own techniques (raytrace/lens_path.cpp)
  if (kind_ != Kind::focal) return sample_disk_connection(p, rng);
  Connection c;
  if (!(p.z() > 0)) return c;
  // Focal: a uniform point on the mask, back through the lens to a direction.
  const Eigen::Vector2d m = mask_.sample_uniform(rng.uniform(), rng.uniform());
  const Eigen::Vector3d d = Eigen::Vector3d(m.x(), m.y(), -focal_length_m_).normalized();
  const double t = p.z() / (-d.z());
  const double x = p.x() + t * d.x(), y = p.y() + t * d.y();
  if (x * x + y * y > radius_m_ * radius_m_) return c;
  const double cos_g = -d.z();
  c.direction = d;
  c.distance_m = t;
  c.factor = mask_.area_m2() * cos_g * cos_g * cos_g / (focal_length_m_ * focal_length_m_);
  c.valid = true;
  return c;
}

double Receiver::connection_pdf(const Eigen::Vector3d& p, const Eigen::Vector3d& d) const {
  STRAY_CHECK(kind_ != Kind::lens);
  if (!(p.z() > 0) || !(d.z() < 0)) return 0.0;
  const double t = p.z() / (-d.z());
  const double x = p.x() + t * d.x(), y = p.y() + t * d.y();
  if (x * x + y * y > radius_m_ * radius_m_) return 0.0;
  if (kind_ != Kind::focal) return disk_connection_pdf(p, d);
  const double cos_r = -d.z();
  const Eigen::Vector2d m = landing_point_m(d);
  if (!mask_.transmits(m.x(), m.y())) return 0.0;
  return focal_length_m_ * focal_length_m_ / (mask_.area_m2() * cos_r * cos_r * cos_r);
}

Receiver::Connection Receiver::sample_disk_connection(const Eigen::Vector3d& p, Rng& rng) const {
  Connection c;
  if (!(p.z() > 0)) return c;
  // Uniform point on the disk.
  const double r = radius_m_ * std::sqrt(rng.uniform());
  const double phi = 2 * kPi * rng.uniform();
  const Eigen::Vector3d y(r * std::cos(phi), r * std::sin(phi), 0.0);
  const Eigen::Vector3d v = y - p;
  const double dist = v.norm();
  c.direction = v / dist;
  const double cos_r = -c.direction.z();
  if (!(cos_r > 0)) return c;
  c.distance_m = dist;
  c.factor = cos_r * kPi * radius_m_ * radius_m_ / (dist * dist);
  c.valid = true;
  return c;
}

double Receiver::disk_connection_pdf(const Eigen::Vector3d& p, const Eigen::Vector3d& d) const {
  if (!(p.z() > 0) || !(d.z() < 0)) return 0.0;
  const double t = p.z() / (-d.z());
  const double x = p.x() + t * d.x(), y = p.y() + t * d.y();
  if (x * x + y * y > radius_m_ * radius_m_) return 0.0;
  return t * t / (-d.z() * kPi * radius_m_ * radius_m_);
}

}  // namespace stray::raytrace
