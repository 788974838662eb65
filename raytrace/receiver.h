#pragma once
// The receivers of docs/model.md §1, both in the exit plane z = 0 of the sensor frame (boresight +z,
// light travelling towards −z, baffle over 0 ≤ z ≤ L):
//  - exit:  the exit-aperture disk of radius R as a virtual surface; E_out is the mean irradiance
//           over its area πR².
//  - focal: the ideal lens of clear radius R in the same plane; a ray of direction d crossing it
//           lands on the focal plane z = −f at (f·d_x/(−d_z), f·d_y/(−d_z)) and reaches the
//           detector when the FocalMask transmits there; E_out is the mean irradiance over the
//           mask's transmitting area.
//  - lens:  a traced lens (raytrace/traced_lens.h) behind the exit disk: the detector is the lens's
//           detector plane in the scene and the mask applies at the traced landing point;
//           averaging_area_m2() is the mask's. Its next-event techniques (onto the lens's first
//           surface, and onto the mask from inside the lens) are in raytrace/lens_path.cpp,
//           with the LensGeometry they need; cross() and sample_connection() are the exit disk's.
// PST = P_received / (E_in · averaging_area_m2()).
//
// Next-event estimation from a surface point p: `sample_connection` picks a direction towards the
// receiver with a known density and returns the geometric factor G so that the expected received
// power of a unit-throughput vertex is  E[f(wi, ω)·cos θ_s·G·V(p → aperture)]:
//  - exit:  a uniform point y on the disk; ω = (y − p)/r, G = cos θ_r·πR²/r² (cos θ_r = −ω_z);
//  - focal: a uniform point m on the mask, mapped back through the lens to ω ∝ (m_x, m_y, −f)
//           (every ray of that direction crossing the lens lands on m); valid when the ray from p
//           crosses the lens disk; G = 1/pdf(ω) = A_mask·cos³γ/f², cos γ = −ω_z. Sampling the mask
//           instead of the lens avoids wasting shadow rays on directions outside the field.
#include <memory>

#include <Eigen/Core>

#include "core/random.h"
#include "geometry/focal_mask.h"
#include "raytrace/lens_scatter.h"

namespace stray::raytrace {

class Receiver {
 public:
  enum class Kind { exit, focal, lens };

  static Receiver exit_aperture(double radius_m);
  static Receiver focal_plane(double radius_m, double focal_length_m, const geometry::FocalMask& mask);
  // The traced lens's detector with `mask` (in detector-plane metres, scaled to the lens's EFL);
  // radius_m is the exit disk that next-event estimation aims at.
  struct LensGeometry {
    double inner_top_z_m = 0.0;  // the top of the lens's first surface: below it (above the detector) the lens's inside
    double detector_z_m = 0.0;
    double detector_reflectance = 0.0;
  };
  static Receiver traced_lens(double radius_m, double efl_m, const geometry::FocalMask& mask, const LensGeometry& lens);
  const LensGeometry& lens() const { return lens_; }

  // The ideal lens with the lumped scatter of raytrace/lens_scatter.h in its aperture plane (focal
  // only; an empty model is no scatter). The same receiver with another mask (focal maps).
  Receiver with_lens_scatter(std::shared_ptr<const LensScatter> scatter) const;
  Receiver with_mask(const geometry::FocalMask& mask) const;
  // The lumped scatter, or nullptr when there is none.
  const LensScatter* lens_scatter() const { return scatter_ && !scatter_->empty() ? scatter_.get() : nullptr; }
  const std::shared_ptr<const LensScatter>& lens_scatter_model() const { return scatter_; }

  Kind kind() const { return kind_; }
  const char* name() const { return kind_ == Kind::exit ? "exit" : "focal"; }
  bool traced() const { return kind_ == Kind::lens; }
  double aperture_radius_m() const { return radius_m_; }
  double focal_length_m() const { return focal_length_m_; }
  const geometry::FocalMask& mask() const { return mask_; }
  // The area E_out is averaged over: πR² (exit) or the mask's transmitting area (focal).
  double averaging_area_m2() const;

  struct Crossing {
    bool through_aperture = false;  // the ray crosses the aperture disk at t < tmax: it ends there
    bool detected = false;          // ... and reaches the detector (always for exit; mask for focal)
  };
  // Does the ray o + t·d (t > 0, t < tmax_m) cross the aperture disk going down (d_z < 0)?
  Crossing cross(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction, double tmax_m) const;

  struct Connection {
    Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // unit, from p towards the aperture
    double distance_m = 0.0;  // from p to the aperture plane along direction
    double factor = 0.0;      // G above; 0 when invalid
    bool valid = false;
  };
  Connection sample_connection(const Eigen::Vector3d& p_m, Rng& rng) const;
  // The solid-angle density (1/sr) with which sample_connection(p) produces direction d
  // (= 1/G for a valid connection; 0 where it never goes). Used by multiple importance sampling.
  double connection_pdf(const Eigen::Vector3d& p_m, const Eigen::Vector3d& d) const;

  // Next-event estimation onto the aperture disk itself (the exit receiver's technique, for any
  // kind): the lumped lens scatter's pupil is reached this way, the light then scattered onto the mask.
  Connection sample_disk_connection(const Eigen::Vector3d& p_m, Rng& rng) const;
  double disk_connection_pdf(const Eigen::Vector3d& p_m, const Eigen::Vector3d& d) const;

  // Where a direction lands on the focal plane (metres); meaningful for d_z < 0.
  Eigen::Vector2d landing_point_m(const Eigen::Vector3d& d) const {
    return {focal_length_m_ * d.x() / (-d.z()), focal_length_m_ * d.y() / (-d.z())};
  }

 private:
  Kind kind_ = Kind::exit;
  double radius_m_ = 0.0;
  double focal_length_m_ = 0.0;
  geometry::FocalMask mask_ = geometry::FocalMask::disk(1.0);
  LensGeometry lens_;
  std::shared_ptr<const LensScatter> scatter_;
};

}  // namespace stray::raytrace
