#pragma once
// The lumped lens scatter of the ideal lens (docs/model.md §5.3): one thin surface in the exit-
// aperture plane z = 0 scattering in transmission, then the ideal lens. `--lens-scatter MODEL` /
// `[optics] lens_scatter`, a sum of terms joined by '+':
//   none                          no scatter (the default)
//   abg:A,B,G                     f = A/(B + r^g), r = |β − β0| (direction cosines)
//   table:FILE.csv                a measured BSDF against delta_beta (= r) or against angle_deg
//                                 from the specular direction (r = sin angle, the normal-incidence
//                                 conversion); power law between points, flat below the first,
//                                 the last segment's slope continued beyond the last
//   roughness:SIGMA_NM[,SURFACES[,L[,S]]]
//                                 SURFACES (default 1) N-BK7 surfaces of rms roughness σ:
//                                 TIS = SURFACES·(2π (n − 1) σ cos θi / λ)², shaped by the Harvey
//                                 law (1 + (r/L)²)^(S/2), L = 0.01, S = −2 by default
//   cl:LEVEL[,SURFACES]           particles at IEST-STD-CC1246E level LEVEL on SURFACES surfaces
//                                 (default 1): TIS = SURFACES·PAC, the diffraction lobe of
//                                 raytrace/particle_scatter.h; PAC more is absorbed
// Every term is f_i(θi, r) = T_i(θi)·h_i(r)/Z_i(θi): its lobe h_i normalised over the unit β-disk
// (Z_i, raytrace/radial_lobe.h) to its total integrated scatter T_i — for abg and table T_i = Z_i
// (the BSDF is used as given), for roughness the scalar-theory TIS, for cl the covered fraction.
// So TIS(θi) = Σ T_i(θi) exactly, and the unscattered (specular) beam keeps 1 − Σ (T_i + absorbed_i).
//
// Directions are the light's own, in the sensor frame, travelling down (d_z < 0); θi the angle to
// the axis; β = (d_x, d_y), unchanged by the thin surface for the specular beam.
#include <array>
#include <filesystem>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/random.h"
#include "raytrace/incidence_table.h"
#include "raytrace/radial_lobe.h"

namespace stray::raytrace {

class LensScatter {
 public:
  enum class TermKind { abg, table, roughness, particles };
  struct Term {
    std::string description;  // as written, e.g. "cl:300"
    TermKind kind = TermKind::abg;
    RadialLobe lobe;
    IncidenceTable lobe_disk;  // Z_i(θi)
    double tis_normal = 0.0;   // roughness: TIS at normal incidence; particles: SURFACES·PAC
    double absorbed = 0.0;     // particles: SURFACES·PAC taken out of the beam unscattered
    double level = 0.0;        // particles: the cleanliness level
    double surfaces = 1.0;
    double total(double theta_i_rad) const;  // T_i(θi)
  };

  static constexpr std::size_t kMaxTerms = 8;
  struct Sample {
    Eigen::Vector3d direction = Eigen::Vector3d::Zero();
    double pdf_sr = 0.0;
    std::size_t term = 0;  // the term it was drawn from
    bool valid = false;
  };

  // An incoming direction's own quantities (θi, β0, each term's T_i/Z_i, the TIS), computed once
  // for the several evaluations and samples of one pupil crossing.
  struct Incident {
    Eigen::Vector2d beta = Eigen::Vector2d::Zero();
    double theta_rad = 0.0;
    double tis = 0.0;
    std::array<double, kMaxTerms> scale{};  // T_i(θi)/Z_i(θi)
    std::array<double, kMaxTerms> total{};  // T_i(θi)
  };
  Incident incident(const Eigen::Vector3d& d_in) const;
  // The same about the lobe centre d_center (the specular direction) with the terms' totals T_i
  // taken at incidence theta_tis_rad: a lens surface's scatter (raytrace/surface_scatter.h), whose
  // lobe is centred on the refracted or reflected beam while the TIS depends on the incidence.
  Incident incident(const Eigen::Vector3d& d_center, double theta_tis_rad) const;
  // f(d_in → d_out), with each term's share in per_term[i] when given.
  double eval(const Incident& in, const Eigen::Vector3d& d_out, double* per_term = nullptr) const;
  double pdf(const Incident& in, const Eigen::Vector3d& d_out) const;  // eval·cos θ_out / TIS
  Sample sample(const Incident& in, Rng& rng) const;

  LensScatter() = default;  // none
  struct ParseOptions {
    // The roughness term's index step Δn in TIS = (2π Δn σ cos θi/λ)²; unset: n − 1 of N-BK7 at the
    // wavelength (the lumped model's refracting surfaces).
    double index_step = 0.0;
    // One lens surface (raytrace/surface_scatter.h): a SURFACES parameter is refused.
    bool one_surface = false;
  };
  // Parse MODEL (see above). `context` names the flag or key in errors; table files are relative
  // to base_dir; the wavelength sets the roughness TIS and the particle diffraction.
  static LensScatter parse(std::string_view text, std::string_view context, double wavelength_m,
                           const std::filesystem::path& base_dir, const ParseOptions& options);
  static LensScatter parse(std::string_view text, std::string_view context, double wavelength_m,
                           const std::filesystem::path& base_dir = {}) {
    return parse(text, context, wavelength_m, base_dir, ParseOptions{});
  }

  // A measured table (the `table:` term's file): header `delta_beta,bsdf_sr` or
  // `angle_deg,bsdf_sr`, then rows; InputError naming `file`:LINE.
  static RadialLobe read_table(std::istream& in, const std::string& file);

  bool empty() const { return terms_.empty(); }
  const std::string& description() const { return description_; }  // "none" when empty
  std::size_t term_count() const { return terms_.size(); }
  const Term& term(std::size_t i) const { return terms_[i]; }

  double tis(const Eigen::Vector3d& d_in) const;
  double absorbed() const;  // Σ absorbed_i: taken out of the beam unscattered (particles)
  double specular_transmittance(const Eigen::Vector3d& d_in) const;
  double eval(const Eigen::Vector3d& d_in, const Eigen::Vector3d& d_out) const;  // 1/sr
  // Solid-angle density of sample(): eval·cos θ_out / TIS(θi).
  double pdf(const Eigen::Vector3d& d_in, const Eigen::Vector3d& d_out) const;

  // A scattered direction with density pdf(d_in, ·): a term by T_i/TIS, then its lobe.
  Sample sample(const Eigen::Vector3d& d_in, Rng& rng) const;

  struct Incoming {
    Eigen::Vector3d d_in = Eigen::Vector3d::Zero();  // the light's direction before the scatter
    double weight = 0.0;  // f(d_in → d_out)·cos θi / density of d_in (per sr)
    std::size_t term = 0;
    bool valid = false;
  };
  // The adjoint: for light leaving in d_out, an incoming direction: a term i with probability
  // T_i(θ_out)/Σ T(θ_out), β_in about β_out from its lobe; weight = T_i(θi) Z_i(θ_out)/(Z_i(θi) P_i).
  Incoming sample_incoming(const Eigen::Vector3d& d_out, Rng& rng) const;

 private:
  std::vector<Term> terms_;
  std::string description_ = "none";
};

}  // namespace stray::raytrace
