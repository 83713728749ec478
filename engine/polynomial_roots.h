#pragma once
// Real roots of low-degree polynomials inside an interval, by isolating them
// between the roots of the derivative (Yuksel, "High-Performance Polynomial
// Root Finding for Graphics", HPG 2022): between two consecutive critical
// points the polynomial is monotonic, so a sign change brackets exactly one
// root, found by Newton steps that fall back on bisection. Unlike Ferrari's
// closed form for quartics this never loses a root to cancellation; it can
// only miss a root of even multiplicity (a tangent ray), which is harmless.
// Runs in double, with fixed-size arrays only, so it works in CUDA too.
#include "engine/hostdevice.h"

namespace penumbra {

namespace detail {

/// c[0] + c[1] x + ... + c[degree] x^degree by Horner's rule.
PN_HOST_DEVICE inline double evaluatePolynomial(const double* c, int degree, double x) {
  double v = c[degree];
  for (int i = degree - 1; i >= 0; --i) v = v * x + c[i];
  return v;
}

/// The one root of a monotonic polynomial in [lo, hi], given opposite signs at the ends.
PN_HOST_DEVICE inline double bracketedRoot(const double* c, const double* derivative, int degree, double lo,
                                           double hi, double fLo) {
  double x = 0.5 * (lo + hi);
  for (int iteration = 0; iteration < 80; ++iteration) {
    const double f = evaluatePolynomial(c, degree, x);
    if (f == 0.0) return x;
    if ((f < 0.0) == (fLo < 0.0)) {
      lo = x;
      fLo = f;
    } else {
      hi = x;
    }
    const double slope = evaluatePolynomial(derivative, degree - 1, x);
    double next = slope != 0.0 ? x - f / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // Newton left the bracket
    if (next == x || hi - lo <= 4e-16 * (hi > 0 ? hi : -hi) + 1e-300) return next;
    x = next;
  }
  return x;
}

}  // namespace detail

/// The distinct real roots of c[0] + ... + c[Degree] x^Degree in [lo, hi],
/// ascending, written to roots (room for Degree); returns how many.
template <int Degree>
PN_HOST_DEVICE inline int polynomialRoots(const double* c, double lo, double hi, double* roots) {
  if constexpr (Degree == 1) {
    if (c[1] == 0.0) return 0;
    const double x = -c[0] / c[1];
    if (!(x >= lo && x <= hi)) return 0;
    roots[0] = x;
    return 1;
  } else {
    double derivative[Degree];
    for (int i = 0; i < Degree; ++i) derivative[i] = double(i + 1) * c[i + 1];
    double critical[Degree - 1];
    const int criticalCount = polynomialRoots<Degree - 1>(derivative, lo, hi, critical);
    int count = 0;
    double a = lo;
    double fa = detail::evaluatePolynomial(c, Degree, a);
    if (fa == 0.0) roots[count++] = a;
    for (int i = 0; i <= criticalCount; ++i) {
      const double b = i < criticalCount ? critical[i] : hi;
      const double fb = detail::evaluatePolynomial(c, Degree, b);
      if (count == Degree) break;  // only rounding could find more
      if (fb == 0.0) {
        if (count == 0 || roots[count - 1] != b) roots[count++] = b;
      } else if (fa != 0.0 && (fa < 0.0) != (fb < 0.0)) {
        roots[count++] = detail::bracketedRoot(c, derivative, Degree, a, b, fa);
      }
      a = b;
      fa = fb;
    }
    return count;
  }
}

}  // namespace penumbra
