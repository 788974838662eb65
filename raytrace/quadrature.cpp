#include "raytrace/quadrature.h"

#include <algorithm>
#include <cmath>

namespace stray::raytrace {
namespace {

double simpson_step(const std::function<double(double)>& f, double a, double b, double fa, double fm,
                    double fb, double whole, double tol, int depth) {
  const double m = 0.5 * (a + b);
  const double lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = f(lm), frm = f(rm);
  const double left = (m - a) / 6 * (fa + 4 * flm + fm);
  const double right = (b - m) / 6 * (fm + 4 * frm + fb);
  const double delta = left + right - whole;
  if (!std::isfinite(delta)) return left + right;  // NaN/inf never converges: hand it back, callers refuse it
  if (depth <= 0 || std::abs(delta) <= 15 * tol) return left + right + delta / 15;
  return simpson_step(f, a, m, fa, flm, fm, left, tol / 2, depth - 1) +
         simpson_step(f, m, b, fm, frm, fb, right, tol / 2, depth - 1);
}

}  // namespace

double integrate(const std::function<double(double)>& f, double a, double b, double rel_tol) {
  if (!(b > a)) return 0.0;
  const int panels = 16;
  double coarse = 0.0;
  for (int i = 0; i < panels; ++i) {
    const double x0 = a + (b - a) * i / panels, x1 = a + (b - a) * (i + 1) / panels;
    coarse += (x1 - x0) / 6 * (f(x0) + 4 * f(0.5 * (x0 + x1)) + f(x1));
  }
  if (!std::isfinite(coarse)) return coarse;
  const double tol = rel_tol * std::max(std::abs(coarse), 1e-300) / panels;
  double sum = 0.0;
  for (int i = 0; i < panels; ++i) {
    const double x0 = a + (b - a) * i / panels, x1 = a + (b - a) * (i + 1) / panels;
    const double f0 = f(x0), fm = f(0.5 * (x0 + x1)), f1 = f(x1);
    sum += simpson_step(f, x0, x1, f0, fm, f1, (x1 - x0) / 6 * (f0 + 4 * fm + f1), tol, 40);
  }
  return sum;
}

double annulus_integral(const std::function<double(double)>& lobe, double s, double rel_tol) {
  const double inner = 1.0 - s;
  auto f = [&](double u) {
    const double w = u * u * (3 - 2 * u);
    const double drdu = 2 * s * 6 * u * (1 - u);
    const double r = inner + 2 * s * w;
    if (r <= 0 || drdu <= 0) return 0.0;
    const double c = std::clamp((1 - s * s - r * r) / (2 * s * r), -1.0, 1.0);
    return lobe(r) * r * 2 * std::acos(-c) * drdu;
  };
  // A lobe's peak at r → 0 lies inside the range when s → 1 (inner < 0.1): a decade of r − inner per piece (near
  // u = 0, r − inner ≈ 6 s u²), so each piece's tolerance is relative to its own integral and a
  // narrow peak the first coarse samples miss is still resolved in a few steps.
  double sum = 0.0, u0 = 0.0;
  for (double d = 1e-12; inner < 0.1 && d < 0.1 && d < 2 * s; d *= 10) {
    const double u1 = std::sqrt(d / (6 * s));
    if (u1 >= 0.5) break;
    sum += integrate(f, u0, u1, rel_tol);
    u0 = u1;
  }
  return sum + integrate(f, u0, 1.0, rel_tol);
}

}  // namespace stray::raytrace
