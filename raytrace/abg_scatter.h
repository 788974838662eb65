#pragma once
// Harvey-Shack ABg scatter (docs/model.md §1) with an optional Lambertian floor:
//     f(wi, wo) = A / (B + |β − β0|^g) + ρ_L/π          [1/sr]
// β = (wo_x, wo_y) and β0 = (−wi_x, −wi_y) are the direction cosines of the scattered and the
// specular direction on the surface plane (local frame, raytrace/scatter_frame.h), |β| ≤ 1.
//
// Sampling, exact (no clipped weights). In direction-cosine space the projected solid angle is
// dω·cos θo = d²β, so the scattered power density over the unit β-disk is f itself. The ABg lobe
// is sampled with density f_ABg(β)/Z(θi) on the unit disk, Z(θi) = ∫_{|β|≤1} A/(B+|β−β0|^g) d²β
// (its directional-hemispherical reflectance), by rejection from the envelope
//     h(r) = c·A/(B' + r²)^{g/2},   B' = B^{2/g},  c = max(1, 2^{g/2−1}),   r = |β − β0|,
// which bounds A/(B + r^g) from above for every r (for g ≤ 2 because (a+b)^{g/2} ≤ a^{g/2}+b^{g/2};
// for g > 2 because (a+b)^{g/2} ≤ 2^{g/2−1}(a^{g/2}+b^{g/2})) and whose radial law
// r/(B'+r²)^{g/2} has a closed-form, invertible CDF. A proposal β = β0 + r(cos φ, sin φ),
// r ≤ 1+|β0|, φ uniform, is kept when |β| ≤ 1 and u·h(r) ≤ A/(B+r^g): kept samples have density
// exactly ∝ f_ABg on the unit disk. The Lambertian floor is chosen with probability ρ_L/(Z+ρ_L), so
//     pdf(wo) = f(wi, wo)·cos θo / (Z(θi) + ρ_L),   weight = f·cos/pdf = Z(θi) + ρ_L.
// Z(θi) is integrated numerically (adaptive Simpson, relative 1e-11) at construction on 1025
// incidence angles and interpolated by a cubic in θi (relative error below 1e-6, tested); a
// configuration with Z + ρ_L > 1 at any incidence returns more power than it receives and is
// refused as an InputError.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/random.h"
#include "raytrace/incidence_table.h"
#include "raytrace/scatter_sample.h"

namespace stray::raytrace {

struct AbgParameters {
  double a = 0.0;            // A, 1/sr
  double b = 0.0;            // B, > 0
  double g = 0.0;            // g, in (0, 4]
  double lambert = 0.0;      // ρ_L, Lambertian floor reflectance
};

class AbgScatter {
 public:
  // Throws InputError naming `label` (e.g. the --material text) for bad parameters.
  AbgScatter(const AbgParameters& params, const std::string& label);

  double eval(const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) const;
  double pdf(const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) const;
  ScatterSample sample(const Eigen::Vector3d& wi, Rng& rng) const;
  // Directional-hemispherical reflectance Z(θi) + ρ_L for incidence wi.
  double albedo(const Eigen::Vector3d& wi) const;
  // The ABg lobe's own reflectance Z(θi) (tabulated) and its direct numerical integral.
  double lobe_reflectance(double theta_i_rad) const;
  double lobe_reflectance_exact(double theta_i_rad) const;
  const AbgParameters& parameters() const { return p_; }
  double max_albedo() const;  // over all incidence angles

 private:
  double lobe(double r) const;  // A/(B + r^g)
  AbgParameters p_;
  double b_prime_ = 0.0, envelope_c_ = 1.0, p_exp_ = 0.0;
  IncidenceTable z_table_;  // Z(θi)
};

}  // namespace stray::raytrace
