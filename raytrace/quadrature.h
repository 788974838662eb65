#pragma once
// Adaptive Simpson quadrature, shared by the scatter models that tabulate their own integrals
// (raytrace/abg_scatter.cpp, raytrace/radial_lobe.cpp).
#include <functional>

namespace stray::raytrace {

// ∫_a^b f to relative tolerance rel_tol of the integral's magnitude: a coarse 16-panel pass fixes
// the absolute tolerance, then each panel is refined adaptively (depth ≤ 40).
double integrate(const std::function<double(double)>& f, double a, double b, double rel_tol);

}  // namespace stray::raytrace
