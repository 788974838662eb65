#pragma once
// Optical glasses: Sellmeier dispersion from the catalogue file (assets/glass/glasses.toml), Zemax
// "model" glasses from (n_d, V_d), the Abbe number, and name look-up with suggestions.
//   Sellmeier:   n² − 1 = Σ_j B_j λ² / (λ² − C_j), λ in µm, C_j in µm².
//   Model glass: n(λ) = n_d + (n_d − 1)/V_d · (λ⁻² − λ_d⁻²) / (λ_F⁻² − λ_C⁻²)
//                (linear in 1/λ², a two-term Cauchy law through n_d with n_F − n_C = (n_d − 1)/V_d,
//                so n(λ_d) = n_d and the V_d of the model is V_d exactly).
#include <array>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace stray::optics {

// Fraunhofer lines used for n_d and V_d (helium d, hydrogen F and C), metres.
inline constexpr double kLineD_m = 587.5618e-9;
inline constexpr double kLineF_m = 486.1327e-9;
inline constexpr double kLineC_m = 656.2725e-9;

enum class Dispersion { sellmeier, model };

struct Glass {
  std::string name;
  Dispersion dispersion = Dispersion::sellmeier;
  std::array<double, 3> b{};      // Sellmeier B_j
  std::array<double, 3> c_um2{};  // Sellmeier C_j [µm²]
  // Model glass: its definition. Catalogue glass: the values the source states (0 when it states none).
  double nd = 0.0;
  double vd = 0.0;
  double min_wavelength_m = 0.0;  // range of the source's fit (a model glass: unlimited)
  double max_wavelength_m = std::numeric_limits<double>::infinity();
  std::string source;

  // Refractive index at a vacuum wavelength; InputError outside the fit's range.
  double index(double wavelength_m) const;
  // V_d = (n_d − 1) / (n_F − n_C) computed from the dispersion formula.
  double abbe_number() const;
};

// A Zemax-style model glass (see the header comment); InputError unless n_d ≥ 1 and V_d > 0.
Glass model_glass(std::string name, double nd, double vd);

class GlassCatalog {
 public:
  // Read a catalogue file ([[glass]] tables; see assets/glass/glasses.toml). InputError with FILE:LINE.
  static GlassCatalog load(const std::filesystem::path& file);
  // The catalogue of the source tree (assets/glass/glasses.toml), read once.
  static const GlassCatalog& standard();
  static std::filesystem::path standard_path();

  // Look a glass up by name or alias, ignoring case. find() throws InputError naming the glass and
  // the closest catalogue names; try_find() returns nullptr.
  const Glass& find(std::string_view name) const;
  const Glass* try_find(std::string_view name) const;
  double index(std::string_view name, double wavelength_m) const { return find(name).index(wavelength_m); }

  // Up to `count` names and aliases nearest to `name` by edit distance (ignoring case), nearest first.
  std::vector<std::string> closest_names(std::string_view name, std::size_t count = 3) const;

  const std::vector<Glass>& glasses() const { return glasses_; }
  // Every alias with the glass it stands for.
  const std::map<std::string, std::string>& aliases() const { return aliases_; }

 private:
  std::vector<Glass> glasses_;
  std::map<std::string, std::size_t> by_key_;    // upper-case name or alias -> glasses_ index
  std::map<std::string, std::string> aliases_;   // alias as written -> glass name
  std::vector<std::string> spellings_;           // names and aliases as written, for suggestions
};

}  // namespace stray::optics
