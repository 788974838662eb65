#pragma once
// stray.PstResult: a traced PST curve (raytrace::PstCurve) with the seed and time of its run;
// python/bind_pst.cpp makes it, bind_albedo.cpp takes it as a PST table.
#include <cstdint>
#include <string>

#include "raytrace/pst_problem.h"

namespace stray::python {

struct PstResult {
  raytrace::PstCurve curve;
  std::uint64_t seed = 1;
  double seconds = 0;
};

}  // namespace stray::python
