#pragma once
// A surface's scatter model, one of docs/model.md §1: absorber | mirror:R | lambertian:ρ |
// abg:A,B,g[,ρ_L]. A closed set held in a std::variant (no virtual call per ray); every call
// dispatches to the model in raytrace/simple_scatter.h or raytrace/abg_scatter.h.
//
// Directions are in the local frame (raytrace/scatter_frame.h): z = the normal on the side the
// light arrives from, wi points back along the incoming ray (wi.z > 0).
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "raytrace/abg_scatter.h"
#include "raytrace/simple_scatter.h"

namespace stray::raytrace {

// Comma-separated finite numbers ("1e-4,2,0.5"); InputError naming `context` otherwise.
std::vector<double> parse_number_list(std::string_view list, std::string_view context);

class ScatterModel {
 public:
  using Variant = std::variant<AbsorberScatter, MirrorScatter, LambertianScatter, AbgScatter>;

  // Parse `absorber`, `mirror:R`, `lambertian:RHO`, `abg:A,B,G[,RHO_LAMBERT]`. Errors are
  // InputError naming `context` (e.g. "--material '*=lambertian:2'") and the reason.
  static ScatterModel parse(std::string_view text, std::string_view context);

  explicit ScatterModel(Variant model, std::string description)
      : model_(std::move(model)), description_(std::move(description)) {}

  double eval(const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) const {
    return std::visit([&](const auto& m) { return m.eval(wi, wo); }, model_);
  }
  double pdf(const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) const {
    return std::visit([&](const auto& m) { return m.pdf(wi, wo); }, model_);
  }
  ScatterSample sample(const Eigen::Vector3d& wi, Rng& rng) const {
    return std::visit([&](const auto& m) { return m.sample(wi, rng); }, model_);
  }
  double albedo(const Eigen::Vector3d& wi) const {
    return std::visit([&](const auto& m) { return m.albedo(wi); }, model_);
  }
  bool is_absorber() const { return std::holds_alternative<AbsorberScatter>(model_); }
  // Only a delta lobe: no next-event estimation at this vertex.
  bool is_specular() const { return std::holds_alternative<MirrorScatter>(model_); }
  const std::string& description() const { return description_; }
  const Variant& model() const { return model_; }

 private:
  Variant model_;
  std::string description_;
};

}  // namespace stray::raytrace
