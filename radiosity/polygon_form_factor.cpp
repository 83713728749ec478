#include "radiosity/polygon_form_factor.h"

#include <algorithm>
#include <array>
#include <utility>
#include <cmath>
#include <limits>
#include <vector>

#include "radiosity/element_geometry.h"

namespace penumbra {
namespace {

constexpr double kPiD = 3.14159265358979323846;

// Below this sine of the angle between two edges they count as parallel: the
// closed form for parallel edges is then off by that relative tilt at most.
constexpr double kParallelSine = 1e-10;
// The adaptive outer integral's absolute tolerance, per unit of both edges'
// lengths, in coordinates scaled to the pair's size (so about that relative
// to the largest terms of the sum).
constexpr double kTolerance = 1e-13;
constexpr int kMaxDepth = 40;
// Edges shorter than this, in the scaled coordinates, are rounding's slivers.
constexpr double kSliver = 1e-12;

/// psi'' = ln sqrt(w^2 + h^2): the double integral of ln r over two parallel
/// segments at distance h is a second difference of psi.
double psi(double w, double h) {
  const double r2 = w * w + h * h;
  if (r2 == 0.0) return 0.0;
  double v = 0.25 * (w * w - h * h) * std::log(r2) - 0.75 * w * w;
  if (h > 0.0) v += h * w * std::atan(w / h);
  return v;
}

/// G' = ln sqrt(w^2 + h^2): the integral of ln r along a line at distance h.
double lineAntiderivative(double w, double h) {
  const double r2 = w * w + h * h;
  if (r2 == 0.0) return 0.0;
  double v = 0.5 * w * std::log(r2) - w;
  if (h > 0.0) v += h * std::atan(w / h);
  return v;
}

/// The integral of ln r over the segment from q0 along unit v for length lq,
/// seen from x; `noise` grows to the largest of the terms it is a difference of.
double logIntegralFromPoint(const DVec3& x, const DVec3& q0, const DVec3& v, double lq, double& noise) {
  const DVec3 d = x - q0;
  const double tau = glm::dot(d, v);
  const double h = glm::length(d - tau * v);
  const double g1 = lineAntiderivative(lq - tau, h), g0 = lineAntiderivative(-tau, h);
  noise = std::max(noise, std::max(std::abs(g1), std::abs(g0)));
  return g1 - g0;
}

// Gauss-Kronrod 7/15 on [-1, 1]: the Kronrod nodes, their weights, and the
// Gauss weights of the odd-indexed nodes (1, 3, 5, 7).
constexpr std::array<double, 8> kNodes{0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                                       0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                                       0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                                       0.207784955007898467600689403773245, 0.0};
constexpr std::array<double, 8> kKronrod{0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                                         0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                                         0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                                         0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr std::array<double, 4> kGauss{0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                                       0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

/// The integral of f over [a, b] to `tolerance`, or to rounding: `noise` is
/// how large the terms that f's value is the difference of can get.
template <class F>
double adaptive(const F& f, double a, double b, double tolerance, double noise, int depth) {
  const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
  std::array<double, 15> values;
  for (int k = 0; k < 7; ++k) {
    values[std::size_t(2 * k)] = f(mid - half * kNodes[std::size_t(k)]);
    values[std::size_t(2 * k + 1)] = f(mid + half * kNodes[std::size_t(k)]);
  }
  values[14] = f(mid);
  double kronrod = kKronrod[7] * values[14], gauss = kGauss[3] * values[14];
  for (int k = 0; k < 7; ++k) {
    const double pair = values[std::size_t(2 * k)] + values[std::size_t(2 * k + 1)];
    kronrod += kKronrod[std::size_t(k)] * pair;
    if (k % 2 == 1) gauss += kGauss[std::size_t(k / 2)] * pair;
  }
  kronrod *= half;
  gauss *= half;
  // |K - G| is mostly the Gauss rule's error; where it is small against the
  // integrand's variation the Kronrod rule's is far smaller still (Piessens'
  // scaling, as in QUADPACK).
  double variation = kKronrod[7] * std::abs(values[14] - kronrod / (2 * half));
  for (int k = 0; k < 7; ++k)
    variation += kKronrod[std::size_t(k)] * (std::abs(values[std::size_t(2 * k)] - kronrod / (2 * half)) +
                                              std::abs(values[std::size_t(2 * k + 1)] - kronrod / (2 * half)));
  variation *= half;
  double error = std::abs(kronrod - gauss);
  if (variation > 0.0 && error > 0.0) error = variation * std::min(1.0, std::pow(200.0 * error / variation, 1.5));
  // Below rounding's share of the integral the estimate says nothing more.
  const double rounding = 100.0 * std::numeric_limits<double>::epsilon() * noise * (b - a);
  if (error <= std::max(tolerance, rounding) || depth >= kMaxDepth) return kronrod;
  return adaptive(f, a, mid, 0.5 * tolerance, noise, depth + 1) + adaptive(f, mid, b, 0.5 * tolerance, noise, depth + 1);
}

/// segmentLogIntegral for two parallel segments: p from p0 along unit u for lp.
double parallelLogIntegral(const DVec3& p0, const DVec3& u, double lp, const DVec3& q0, const DVec3& q1) {
  const double c0 = glm::dot(q0 - p0, u), c1 = glm::dot(q1 - p0, u);
  const double h = 0.5 * (glm::length(q0 - p0 - c0 * u) + glm::length(q1 - p0 - c1 * u));
  const double c = std::min(c0, c1), d = std::max(c0, c1);
  return psi(lp - c, h) - psi(-c, h) - psi(lp - d, h) + psi(-d, h);
}

}  // namespace

double segmentLogIntegral(const DVec3& p0, const DVec3& p1, const DVec3& q0, const DVec3& q1) {
  const double lp = glm::length(p1 - p0), lq = glm::length(q1 - q0);
  if (lp == 0.0 || lq == 0.0) return 0.0;
  const DVec3 u = (p1 - p0) / lp, v = (q1 - q0) / lq;
  const double cosine = glm::dot(u, v);
  if (glm::length(glm::cross(u, v)) < kParallelSine) return parallelLogIntegral(p0, u, lp, q0, q1);

  // The outer integrand is smooth but where p passes the point of q's line
  // closest to it and q's ends: split there, so adaptivity only has to grade
  // towards the ends of pieces.
  const DVec3 w = p0 - q0;
  std::vector<double> cuts{0.0, lp};
  const double closest = (cosine * glm::dot(v, w) - glm::dot(u, w)) / (1.0 - cosine * cosine);
  for (double s : {closest, glm::dot(q0 - p0, u), glm::dot(q1 - p0, u)})
    if (s > 1e-12 * lp && s < (1.0 - 1e-12) * lp) cuts.push_back(s);
  std::sort(cuts.begin(), cuts.end());
  double noise = 0.0;
  const auto inner = [&](double s) { return logIntegralFromPoint(p0 + s * u, q0, v, lq, noise); };
  for (double s : cuts) inner(s);
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    if (cuts[k + 1] - cuts[k] <= 1e-12 * lp) continue;
    sum += adaptive(inner, cuts[k], cuts[k + 1], kTolerance * lq * (cuts[k + 1] - cuts[k]), noise, 0);
  }
  return sum;
}

double polygonFormFactorArea(std::span<const DVec3> i, const DVec3& ni, std::span<const DVec3> j, const DVec3& nj) {
  if (i.size() < 3 || j.size() < 3) return 0.0;
  DVec3 ci(0.0), cj(0.0);
  for (const DVec3& x : i) ci += x;
  for (const DVec3& x : j) cj += x;
  ci /= double(i.size());
  cj /= double(j.size());
  std::vector<DVec3> a = clipPolygonToFront(i, cj, nj);
  std::vector<DVec3> b = clipPolygonToFront(j, ci, ni);
  if (a.size() < 3 || b.size() < 3) return 0.0;

  const DVec3 origin = 0.5 * (ci + cj);
  double scale = 0.0;
  for (const DVec3& x : a) scale = std::max(scale, glm::length(x - origin));
  for (const DVec3& x : b) scale = std::max(scale, glm::length(x - origin));
  if (scale == 0.0) return 0.0;
  for (DVec3& x : a) x = (x - origin) / scale;
  for (DVec3& x : b) x = (x - origin) / scale;
  // Clipping at a shared edge can leave slivers of rounding's size, whose
  // directions are noise: drop them (they move the contour by as little).
  for (std::vector<DVec3>* polygon : {&a, &b}) {
    std::vector<DVec3> kept;
    for (const DVec3& x : *polygon)
      if (kept.empty() || glm::length(x - kept.back()) > kSliver) kept.push_back(x);
    while (kept.size() > 1 && glm::length(kept.front() - kept.back()) <= kSliver) kept.pop_back();
    if (kept.size() < 3) return 0.0;
    *polygon = std::move(kept);
  }

  double sum = 0.0;
  for (std::size_t p = 0; p < a.size(); ++p) {
    const DVec3& p0 = a[p];
    const DVec3& p1 = a[(p + 1) % a.size()];
    const DVec3 ep = p1 - p0;
    const double lp = glm::length(ep);
    if (lp == 0.0) continue;
    for (std::size_t q = 0; q < b.size(); ++q) {
      const DVec3& q0 = b[q];
      const DVec3& q1 = b[(q + 1) % b.size()];
      const DVec3 eq = q1 - q0;
      const double lq = glm::length(eq);
      if (lq == 0.0) continue;
      const double cosine = glm::dot(ep, eq) / (lp * lq);
      if (std::abs(cosine) < 1e-14) continue;
      sum += cosine * segmentLogIntegral(p0, p1, q0, q1);
    }
  }
  return scale * scale * std::abs(sum) / (2.0 * kPiD);
}

}  // namespace penumbra
