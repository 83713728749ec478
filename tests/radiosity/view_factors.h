#pragma once
// Closed-form view factors from the literature (Howell, "A Catalog of
// Radiation Heat Transfer Configuration Factors", cases B-3, C-11, C-14, C-41),
// written out here so the tests do not share code with the library.
#include <cmath>
#include <vector>

#include "engine/math.h"

namespace penumbra::test {

inline constexpr double kPiD = 3.14159265358979323846;

/// C-11: a x b rectangle to an identical, directly opposed parallel one at distance c.
inline double parallelRectangles(double a, double b, double c) {
  const double x = a / c, y = b / c;
  const double x2 = x * x, y2 = y * y;
  // (1 + x2)(1 + y2) / (1 + x2 + y2) is 1 + x2 y2 / (1 + x2 + y2): through
  // log1p, so that far apart (x, y small) the log keeps its digits.
  return 2.0 / (kPiD * x * y) *
         (0.5 * std::log1p(x2 * y2 / (1 + x2 + y2)) + x * std::sqrt(1 + y2) * std::atan(x / std::sqrt(1 + y2)) +
          y * std::sqrt(1 + x2) * std::atan(y / std::sqrt(1 + x2)) - x * std::atan(x) - y * std::atan(y));
}

/// C-14: from rectangle 1 (common edge l, width w) to rectangle 2 (common edge
/// l, height h), perpendicular, sharing the edge l.
inline double perpendicularRectangles(double l, double w, double h) {
  const double H = h / l, W = w / l;
  const double H2 = H * H, W2 = W * W, S = H2 + W2;
  const double a = (1 + W2) * (1 + H2) / (1 + S);
  const double b = std::pow(W2 * (1 + S) / ((1 + W2) * S), W2);
  const double c = std::pow(H2 * (1 + S) / ((1 + H2) * S), H2);
  return (W * std::atan(1 / W) + H * std::atan(1 / H) - std::sqrt(S) * std::atan(1 / std::sqrt(S)) +
          0.25 * std::log(a * b * c)) /
         (kPiD * W);
}

/// Two perpendicular rectangles that touch at one corner only: rectangle 1
/// (edge l along the shared line, width w) beside rectangle 3 (edge l along
/// the same line but on the other side of the corner, height h). By C-14
/// superposition: the floor and the wall extended over both sides share a
/// common edge 2l, and by symmetry the two diagonal exchanges are equal, so
/// F_13 = F_C14(2l, w, h) - F_C14(l, w, h) (per unit area of rectangle 1, whose
/// area is l w; both C-14 values are per unit area of their floors).
inline double perpendicularRectanglesAtCorner(double l, double w, double h) {
  return perpendicularRectangles(2 * l, w, h) - perpendicularRectangles(l, w, h);
}

/// C-41: disk of radius r1 to a coaxial parallel disk of radius r2 at distance h.
inline double coaxialDisks(double r1, double r2, double h) {
  const double R1 = r1 / h, R2 = r2 / h;
  const double X = 1 + (1 + R2 * R2) / (R1 * R1);
  return 0.5 * (X - std::sqrt(X * X - 4 * (R2 / R1) * (R2 / R1)));
}

/// B-3: from a differential area to a parallel a x b rectangle at distance c,
/// the area's normal passing through one corner of the rectangle.
inline double pointToCornerRectangle(double a, double b, double c) {
  const double x = a / c, y = b / c;
  return (x / std::sqrt(1 + x * x) * std::atan(y / std::sqrt(1 + x * x)) +
          y / std::sqrt(1 + y * y) * std::atan(x / std::sqrt(1 + y * y))) /
         (2 * kPiD);
}

/// A regular n-gon with the area of the disk of radius r, centred at height z,
/// counter-clockwise seen from +z when facing up (else from -z).
inline std::vector<DVec3> diskPolygon(double r, double z, int n, bool facingUp) {
  const double scaled = r * std::sqrt(2 * kPiD / (n * std::sin(2 * kPiD / n)));
  std::vector<DVec3> v;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * kPiD * k / n * (facingUp ? 1 : -1);
    v.emplace_back(scaled * std::cos(a), scaled * std::sin(a), z);
  }
  return v;
}

}  // namespace penumbra::test
