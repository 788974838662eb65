#include "app/starmap_options.h"

namespace stray::app {

sensor::StarmapperInputs parse_sets(const std::vector<std::string>& sets) {
  sensor::StarmapperInputs in;
  for (const auto& s : sets) sensor::set_starmapper_assignment(in, s);
  return in;
}

nlohmann::json inputs_json(const sensor::StarmapperInputs& in) {
  nlohmann::json j;
  for (const auto& k : sensor::starmapper_keys()) j[k.key] = in.*(k.field) / k.si_per_unit;
  return j;
}

}  // namespace stray::app
