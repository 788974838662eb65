#include "raytrace/scatter_model.h"

#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"

namespace stray::raytrace {
std::vector<double> parse_number_list(std::string_view list, std::string_view context) {
  std::vector<double> values;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = list.find(',', begin);
    const std::string_view token =
        list.substr(begin, comma == std::string_view::npos ? std::string_view::npos : comma - begin);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (token.empty() || ec != std::errc() || ptr != token.data() + token.size())
      throw_input_error("{}: '{}' is not a number", context, token);
    if (!std::isfinite(v)) throw_input_error("{}: '{}' is not a finite number", context, token);
    values.push_back(v);
    if (comma == std::string_view::npos) break;
    begin = comma + 1;
  }
  return values;
}

ScatterModel ScatterModel::parse(std::string_view text, std::string_view context) {
  const std::size_t colon = text.find(':');
  const std::string_view name = text.substr(0, colon);
  const std::string_view params = colon == std::string_view::npos ? std::string_view{} : text.substr(colon + 1);
  const std::string label(context);
  auto numbers = [&](std::size_t lo, std::size_t hi) {
    if (colon == std::string_view::npos)
      throw_input_error("{}: model '{}' needs parameters ({}:...)", context, name, name);
    auto v = parse_number_list(params, context);
    if (v.size() < lo || v.size() > hi)
      throw_input_error("{}: model '{}' takes {} parameter(s), got {}", context, name,
                        lo == hi ? std::to_string(lo) : fmt::format("{} or {}", lo, hi), v.size());
    return v;
  };
  auto reflectance = [&](double r, const char* what) {
    if (!(r >= 0 && r <= 1)) throw_input_error("{}: {} must be in [0, 1] (got {})", context, what, r);
    return r;
  };
  if (name == "absorber") {
    if (colon != std::string_view::npos) throw_input_error("{}: 'absorber' takes no parameters", context);
    return ScatterModel(AbsorberScatter{}, "absorber");
  }
  if (name == "mirror") {
    const double r = reflectance(numbers(1, 1)[0], "mirror reflectance R");
    return ScatterModel(MirrorScatter{r}, fmt::format("mirror:{}", r));
  }
  if (name == "lambertian") {
    const double r = reflectance(numbers(1, 1)[0], "Lambertian reflectance ρ");
    return ScatterModel(LambertianScatter{r}, fmt::format("lambertian:{}", r));
  }
  if (name == "abg") {
    const auto v = numbers(3, 4);
    AbgParameters p{v[0], v[1], v[2], v.size() > 3 ? v[3] : 0.0};
    return ScatterModel(AbgScatter(p, label), fmt::format("abg:{},{},{},{}", p.a, p.b, p.g, p.lambert));
  }
  throw_input_error("{}: unknown scatter model '{}' (absorber, mirror:R, lambertian:RHO, abg:A,B,G[,RHO])",
                    context, name);
}

}  // namespace stray::raytrace
