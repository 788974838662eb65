#pragma once
// The PST interpolation table (not raytrace::PstCurve, the traced result): a PST curve as written by `stray pst --out pst.csv` (docs/cli.md): a header line starting
// "theta_deg,psi_deg,pst,pst_err" (further columns ignored) and one line per (θ, ψ) sample.
//
// Interpolation: within one ψ, log-linear in θ between neighbouring samples
// (PST = PST_i^(1−t) · PST_{i+1}^t), linear where either value is 0; held constant beyond the
// sampled θ range (the part of E_n falling outside is reported separately). Several ψ values:
// linear in ψ between the neighbouring sampled azimuths, periodic over 360°. One ψ value: the
// curve is taken as axially symmetric.
//
// Errors: the samples' 1σ errors are treated as independent (each angle is traced separately);
// a linear functional Σ w_b PST(θ_b, ψ_b) gets σ² = Σ_k (∂/∂PST_k)² σ_k².
#include <string>
#include <vector>

#include "albedo/entrance_irradiance.h"

namespace stray::albedo {

struct PstSample {
  double theta_rad = 0, psi_rad = 0, pst = 0, pst_err = 0;
};

class PstTable {
 public:
  static PstTable read_csv(const std::string& path);
  explicit PstTable(std::vector<PstSample> samples, std::string source = "pst");
  PstTable() = default;

  // PST at (θ, ψ); if `gradient` is given, adds weight · ∂PST/∂PST_k to (*gradient)[k] (k indexes
  // samples()).
  double at(double theta_rad, double psi_rad, std::vector<double>* gradient = nullptr, double weight = 1.0) const;
  // Propagated 1σ error of a functional whose gradient over the samples is `gradient`.
  double error_of(const std::vector<double>& gradient) const;

  const std::vector<PstSample>& samples() const { return samples_; }
  bool axially_symmetric() const { return groups_.size() == 1; }
  std::size_t azimuths() const { return groups_.size(); }
  double min_theta_rad() const { return min_theta_; }
  double max_theta_rad() const { return max_theta_; }
  const std::string& source() const { return source_; }

 private:
  struct Group {
    double psi_rad;
    std::vector<std::size_t> index;  // samples of this ψ, sorted by θ
  };
  double at_group(const Group& g, double theta_rad, std::vector<double>* gradient, double weight) const;

  std::vector<PstSample> samples_;
  std::vector<Group> groups_;  // sorted by ψ
  double min_theta_ = 0, max_theta_ = 0;
  std::string source_;
};

// Σ over the (θ, ψ) bins of E_n · PST at the bin centre.
struct PstConvolution {
  double irradiance_w_m2 = 0.0;
  double error_w_m2 = 0.0;                 // 1σ, from the PST errors
  double normal_outside_range_w_m2 = 0.0;  // E_n in bins outside the sampled θ range
};
PstConvolution convolve(const AlbedoSpectrum& spectrum, const PstTable& pst);

// The Sun's share E_s · PST(θ_sun, ψ_sun) (zero when Earth blocks it or it is behind the entrance).
PstConvolution sun_through_pst(const AlbedoScene& scene, const PstTable& pst);

}  // namespace stray::albedo
