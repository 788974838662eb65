#include "raytrace/material_map.h"

#include "core/error.h"

namespace stray::raytrace {

MaterialRule parse_material_rule(std::string_view text, std::string_view source) {
  const std::string context = fmt::format("{} '{}'", source, text);
  const std::size_t eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw_input_error("{}: expected PATTERN=MODEL[:PARAMS]", context);
  return MaterialRule{std::string(text.substr(0, eq)), ScatterModel::parse(text.substr(eq + 1), context), context};
}

bool pattern_matches(std::string_view pattern, std::string_view name) {
  // Iterative glob with backtracking to the last '*'.
  std::size_t p = 0, n = 0, star = std::string_view::npos, mark = 0;
  while (n < name.size()) {
    if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      mark = n;
    } else if (p < pattern.size() && pattern[p] == name[n]) {
      ++p;
      ++n;
    } else if (star != std::string_view::npos) {
      p = star + 1;
      n = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

std::vector<ScatterModel> assign_materials(const std::vector<MaterialRule>& rules,
                                           const std::vector<std::string>& part_names) {
  std::vector<ScatterModel> models;
  models.reserve(part_names.size());
  for (const auto& part : part_names) {
    const MaterialRule* match = nullptr;
    for (const auto& rule : rules)
      if (pattern_matches(rule.pattern, part)) {
        match = &rule;
        break;
      }
    if (!match) {
      std::string patterns;
      for (const auto& rule : rules) {
        if (!patterns.empty()) patterns.append(", ");
        patterns.append(rule.pattern);
      }
      throw_input_error("--material: mesh part '{}' matches no material pattern ({}); add a rule such as "
                        "--material '{}=absorber' or '*=absorber'", part, patterns.empty() ? "none given" : patterns, part);
    }
    models.push_back(match->model);
  }
  return models;
}

}  // namespace stray::raytrace
