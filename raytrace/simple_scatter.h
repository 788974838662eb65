#pragma once
// The simple surface scatter models of docs/model.md §1: absorber, mirror (specular R) and Lambertian
// (BRDF ρ/π). Local frame as in raytrace/scatter_frame.h (z = normal on the incident side).
// Each model: eval (BRDF, 1/sr), sample (direction + weight f·cos/pdf), pdf (1/sr), albedo
// (directional-hemispherical reflectance for incidence wi).
#include <cmath>

#include <Eigen/Core>

#include "core/random.h"
#include "core/units.h"
#include "raytrace/scatter_sample.h"

namespace stray::raytrace {

// Every ray ends on an absorber.
struct AbsorberScatter {
  double eval(const Eigen::Vector3d&, const Eigen::Vector3d&) const { return 0.0; }
  double pdf(const Eigen::Vector3d&, const Eigen::Vector3d&) const { return 0.0; }
  ScatterSample sample(const Eigen::Vector3d&, Rng&) const { return {}; }
  double albedo(const Eigen::Vector3d&) const { return 0.0; }
};

// Specular reflection with reflectance R (a delta lobe: eval and pdf are zero for any given wo).
struct MirrorScatter {
  double reflectance = 1.0;
  double eval(const Eigen::Vector3d&, const Eigen::Vector3d&) const { return 0.0; }
  double pdf(const Eigen::Vector3d&, const Eigen::Vector3d&) const { return 0.0; }
  ScatterSample sample(const Eigen::Vector3d& wi, Rng&) const {
    ScatterSample s;
    s.wo = Eigen::Vector3d(-wi.x(), -wi.y(), wi.z());
    s.weight = reflectance;
    s.specular = true;
    s.valid = reflectance > 0.0;
    return s;
  }
  double albedo(const Eigen::Vector3d&) const { return reflectance; }
};

// Lambertian reflection, BRDF ρ/π; cosine-weighted sampling, so the weight is ρ.
struct LambertianScatter {
  double reflectance = 0.0;
  double eval(const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) const {
    return (wi.z() > 0 && wo.z() > 0) ? reflectance / kPi : 0.0;
  }
  double pdf(const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) const {
    return (wi.z() > 0 && wo.z() > 0) ? wo.z() / kPi : 0.0;
  }
  ScatterSample sample(const Eigen::Vector3d& wi, Rng& rng) const {
    ScatterSample s;
    if (!(reflectance > 0.0) || wi.z() <= 0) return s;
    s.wo = cosine_hemisphere(rng.uniform(), rng.uniform());
    if (s.wo.z() <= 0) return s;
    s.pdf_sr = s.wo.z() / kPi;
    s.weight = reflectance;
    s.valid = true;
    return s;
  }
  double albedo(const Eigen::Vector3d& wi) const { return wi.z() > 0 ? reflectance : 0.0; }

  // Cosine-weighted direction on the upper hemisphere (pdf cos θ / π) from two uniforms.
  static Eigen::Vector3d cosine_hemisphere(double u1, double u2) {
    const double r = std::sqrt(u1);
    const double phi = 2.0 * kPi * u2;
    return {r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0, 1.0 - u1))};
  }
};

}  // namespace stray::raytrace
