#pragma once
// Small helpers shared by the optics TOML readers (lens files, the glass catalogue): where a node
// sits (FILE:LINE) and a TOML integer or float as a double.
#include <optional>
#include <string>

#include <fmt/format.h>
#include <toml++/toml.h>

namespace stray::optics::toml_support {

inline std::string where(const std::string& file, const toml::node& node) {
  const auto& src = node.source();
  return src.begin.line > 0 ? fmt::format("{}:{}", file, src.begin.line) : file;
}

inline std::optional<double> as_number(const toml::node& n) {
  if (auto f = n.as_floating_point()) return f->get();
  if (auto i = n.as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}

}  // namespace stray::optics::toml_support
