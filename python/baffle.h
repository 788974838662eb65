#pragma once
// stray.Baffle: a mesh and where it came from (python/bind_scenario.cpp); pst(baffle=…) traces it.
#include <string>

#include "geometry/mesh.h"

namespace stray::python {

struct Baffle {
  geometry::Mesh mesh;
  std::string source;  // "generated vaned" or the file
};

}  // namespace stray::python
