#include "optics/lens_file.h"

#include <algorithm>
#include <cctype>
#include <string>

#include "core/error.h"
#include "optics/lens_toml.h"
#include "optics/zemax_reader.h"

namespace stray::optics {

Prescription read_lens_file(const std::filesystem::path& file, const GlassCatalog& catalog) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".toml") return read_lens_toml(file, catalog);
  if (ext == ".zmx") return read_zemax(file, catalog);
  throw_input_error("{}: a lens file is .toml or .zmx", file.string());
}

}  // namespace stray::optics
