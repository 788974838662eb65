#pragma once
// Adaptive Simpson quadrature, shared by the scatter models that tabulate their own integrals
// (raytrace/abg_scatter.cpp, raytrace/radial_lobe.cpp).
#include <functional>

namespace stray::raytrace {

// ∫_a^b f to relative tolerance rel_tol of the integral's magnitude: a coarse 16-panel pass fixes
// the absolute tolerance, then each panel is refined adaptively (depth ≤ 40).
double integrate(const std::function<double(double)>& f, double a, double b, double rel_tol);

// The part of a rotationally symmetric lobe's integral over the unit disk that lies in the annulus
// 1 − s ≤ r ≤ 1 + s about a centre at distance s from the disk's centre:
//     ∫_{1−s}^{1+s} lobe(r) r Φ(r, s) dr,   Φ = 2 acos(−(1 − s² − r²)/(2 s r))
// (the angle of the circle of radius r about the centre inside the disk), in u with
// r = 1 − s + 2s·(3u² − 2u³), which smooths Φ's square-root ends. s ∈ (0, 1].
double annulus_integral(const std::function<double(double)>& lobe, double s, double rel_tol);

}  // namespace stray::raytrace
