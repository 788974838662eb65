#include "optics/prescription.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace stray::optics {
namespace {

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

std::optional<double> parse_double(std::string_view s) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

}  // namespace

std::string Material::name() const {
  switch (kind) {
    case MaterialKind::air: return "air";
    case MaterialKind::mirror: return "mirror";
    case MaterialKind::glass: return glass.name;
  }
  return "?";
}

Material material_from_name(std::string_view name, const GlassCatalog& catalog) {
  if (iequals(name, "air")) return Material::air();
  if (iequals(name, "mirror")) return Material::mirror();
  if (name.size() > 6 && iequals(name.substr(0, 6), "model:")) {
    const std::string_view spec = name.substr(6);
    const auto comma = spec.find(',');
    const auto nd = comma == std::string_view::npos ? std::nullopt : parse_double(spec.substr(0, comma));
    const auto vd = comma == std::string_view::npos ? std::nullopt : parse_double(spec.substr(comma + 1));
    if (!nd || !vd) throw_input_error("material '{}': a model glass is written model:ND,VD (e.g. model:1.5168,64.17)", name);
    return Material::of(model_glass(std::string(name), *nd, *vd));
  }
  return Material::of(catalog.find(name));
}

double Surface::sag_m(double r_m) const {
  const double c = curvature_per_m, r2 = r_m * r_m;
  const double root = 1.0 - (1.0 + conic) * c * c * r2;
  if (root < 0.0) return std::numeric_limits<double>::quiet_NaN();
  double z = c * r2 / (1.0 + std::sqrt(root));
  double power = r2;
  for (double a : aspheric) {
    z += a * power;
    power *= r2;
  }
  return z;
}

double Surface::sag_slope(double r_m) const {
  const double c = curvature_per_m, r2 = r_m * r_m;
  const double root = 1.0 - (1.0 + conic) * c * c * r2;
  if (root < 0.0) return std::numeric_limits<double>::quiet_NaN();
  double slope = c * r_m / std::sqrt(root);
  double power = r_m;  // d/dr r^(2i+2) = (2i+2) r^(2i+1)
  for (std::size_t i = 0; i < aspheric.size(); ++i) {
    slope += aspheric[i] * static_cast<double>(2 * i + 2) * power;
    power *= r2;
  }
  return slope;
}

std::size_t Prescription::stop_index() const {
  for (std::size_t i = 0; i < surfaces.size(); ++i)
    if (surfaces[i].is_stop) return i;
  return 0;
}

double Prescription::index_after(std::size_t i, double wavelength_m) const {
  STRAY_CHECK(i < surfaces.size());
  // Walk back over mirrors: the light after a mirror is in the medium before it.
  for (std::size_t j = i + 1; j-- > 0;) {
    const Material& m = surfaces[j].material;
    if (m.kind == MaterialKind::air) return 1.0;
    if (m.kind == MaterialKind::glass) return m.glass.index(wavelength_m);
  }
  return 1.0;  // object space
}

double Prescription::index_before(std::size_t i, double wavelength_m) const {
  return i == 0 ? 1.0 : index_after(i - 1, wavelength_m);
}

int Prescription::direction_after(std::size_t i) const {
  STRAY_CHECK(i < surfaces.size());
  int direction = 1;
  for (std::size_t j = 0; j <= i; ++j)
    if (surfaces[j].material.kind == MaterialKind::mirror) direction = -direction;
  return direction;
}

double Prescription::vertex_z_m(std::size_t i) const {
  STRAY_CHECK(i <= surfaces.size());
  double z = 0.0;
  for (std::size_t j = 0; j < i; ++j) z += surfaces[j].thickness_m;
  return z;
}

bool Prescription::has_mirror() const {
  for (const auto& s : surfaces)
    if (s.material.kind == MaterialKind::mirror) return true;
  return false;
}

void Prescription::validate() const {
  const std::string& at = source.empty() ? name : source;
  if (surfaces.empty()) throw_input_error("{}: the lens has no surfaces", at);
  if (wavelengths_m.empty()) throw_input_error("{}: the lens has no wavelength", at);
  for (double w : wavelengths_m)
    if (!(w > 0.0) || !std::isfinite(w)) throw_input_error("{}: wavelength {} m is not positive", at, w);
  if (primary_wavelength >= wavelengths_m.size())
    throw_input_error("{}: primary wavelength {} of {} does not exist", at, primary_wavelength + 1, wavelengths_m.size());
  if (entrance_pupil_diameter_m && image_f_number) throw_input_error("{}: both an entrance pupil and an F/# given", at);
  if (entrance_pupil_diameter_m && !(*entrance_pupil_diameter_m > 0.0 && std::isfinite(*entrance_pupil_diameter_m)))
    throw_input_error("{}: entrance pupil diameter {} must be positive", at, *entrance_pupil_diameter_m);
  if (image_f_number && !(*image_f_number > 0.0 && std::isfinite(*image_f_number)))
    throw_input_error("{}: F/# {} must be positive", at, *image_f_number);
  int stops = 0;
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    const Surface& s = surfaces[i];
    bool finite = std::isfinite(s.curvature_per_m) && std::isfinite(s.conic) && std::isfinite(s.thickness_m);
    for (double a : s.aspheric) finite = finite && std::isfinite(a);
    if (!finite) throw_input_error("{}: surface {}: curvature, conic, aspheric terms and thickness must be finite", at, i + 1);
    if (s.semi_diameter_m && !(*s.semi_diameter_m > 0.0 && std::isfinite(*s.semi_diameter_m)))
      throw_input_error("{}: surface {}: semi-diameter {} m must be positive", at, i + 1, *s.semi_diameter_m);
    if (s.coating_reflectance && !(*s.coating_reflectance >= 0.0 && *s.coating_reflectance < 1.0))
      throw_input_error("{}: surface {}: coating reflectance {} must be in [0, 1)", at, i + 1, *s.coating_reflectance);
    if (s.is_stop) ++stops;
    if (s.material.kind == MaterialKind::glass) {
      try {
        s.material.glass.index(primary_wavelength_m());
      } catch (const InputError& e) {
        throw_input_error("{}: surface {}: {}", at, i + 1, e.what());
      }
    }
  }
  if (stops > 1) throw_input_error("{}: {} surfaces are marked as the stop; at most one may be", at, stops);
}

}  // namespace stray::optics
