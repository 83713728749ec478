#include "radiosity/open_area.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <numeric>

#include "engine/math.h"
#include "engine/rng.h"
#include "engine/sampling.h"
#include "raytrace/embree_scene.h"

namespace penumbra {
namespace {

Vec3 aroundNormal(const Vec3& local, const Vec3& n) {
  Vec3 t, b;
  orthonormalBasis(n, t, b);
  return local.x * t + local.y * b + local.z * n;
}

/// A point of an element's bilinear map (a triangle: its last corner doubled)
/// at (u, v) in [0, 1)^2, weighted by the map's Jacobian: strata of (u, v)
/// then follow the element's edges on a grid mesh.
struct WeightedPoint {
  DVec3 point;
  double weight;
};

WeightedPoint elementPoint(const RadiosityMesh& mesh, const Element& el, double u, double v) {
  const DVec3 c0 = mesh.corner(el, 0), c1 = mesh.corner(el, 1), c2 = mesh.corner(el, 2);
  const DVec3 c3 = el.vertexCount == 4 ? mesh.corner(el, 3) : c2;
  const DVec3 p = (1 - u) * (1 - v) * c0 + u * (1 - v) * c1 + u * v * c2 + (1 - u) * v * c3;
  const double jacobian =
      glm::length(glm::cross((1 - v) * (c1 - c0) + v * (c2 - c3), (1 - u) * (c3 - c0) + u * (c2 - c1)));
  return {p, jacobian};
}

bool buried(const EmbreeScene& embree, const DVec3& p, const DVec3& n, double margin, Pcg32& rng) {
  constexpr int side = 4;
  static_assert(side * side == kOpenAreaRays);
  const Vec3 origin(p + margin * n), normal(n);
  for (int a = 0; a < side; ++a)
    for (int b = 0; b < side; ++b) {
      const Vec2 u((a + rng.nextFloat()) / side, (b + rng.nextFloat()) / side);
      const Ray ray{origin, 0.0f, aroundNormal(sampleCosineHemisphere(u), normal), kInfinity};
      RayHit hit;
      if (!embree.intersect(ray, hit) || embree.surface(ray, hit).frontFace) return false;
    }
  return true;
}

std::vector<std::size_t> buriedElements(std::span<const double> openFraction) {
  std::vector<std::size_t> buried;
  for (std::size_t j = 0; j < openFraction.size(); ++j)
    if (openFraction[j] <= 0.0) buried.push_back(j);
  return buried;
}

/// Nothing reaches a wholly buried element either (it has no area to receive
/// on), then the row is divided.
double restrictRow(std::span<float> row, double openFraction, std::span<const std::size_t> buried) {
  for (std::size_t j : buried) row[j] = 0.0f;
  return restrictRowToOpenArea(row, openFraction);
}

class OpenAreaRows final : public FormFactorMethod {
 public:
  OpenAreaRows(std::unique_ptr<FormFactorMethod> method, std::span<const double> openFraction)
      : method_(std::move(method)), open_(openFraction), buried_(buriedElements(openFraction)) {}
  const char* name() const override { return method_->name(); }
  void computeRow(std::size_t i, std::span<float> row, FormFactorCounters& counters) const override {
    method_->computeRow(i, row, counters);
    restrictRow(row, open_[i], buried_);
  }

 private:
  std::unique_ptr<FormFactorMethod> method_;
  std::span<const double> open_;
  std::vector<std::size_t> buried_;
};

}  // namespace

std::vector<double> openFractions(const RadiosityMesh& mesh, const EmbreeScene& embree, double margin,
                                  std::uint64_t seed, const WorkDone& elementsDone) {
  std::vector<double> fraction(mesh.size(), 1.0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.size()), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t e = r.begin(); e < r.end(); ++e) {
      constexpr int side = 8;
      static_assert(side * side == kOpenAreaPoints);
      Pcg32 rng(mix64(seed ^ mix64(e * 0xD1B54A32D192ED03ULL + 0x5F0A)), e);
      const Element& el = mesh.elements[e];
      double open = 0.0, total = 0.0;
      for (int a = 0; a < side; ++a)
        for (int b = 0; b < side; ++b) {
          const double u = (a + rng.nextFloat()) / side, v = (b + rng.nextFloat()) / side;
          const WeightedPoint at = elementPoint(mesh, el, u, v);
          total += at.weight;
          if (!buried(embree, at.point, el.normal, margin, rng)) open += at.weight;
        }
      fraction[e] = total > 0.0 ? open / total : 1.0;
    }
    if (elementsDone) elementsDone(r.size());
  });
  return fraction;
}

std::vector<double> closedFractions(const RadiosityMesh& mesh, const EmbreeScene& embree, double margin,
                                    std::uint64_t seed) {
  std::vector<double> fraction(mesh.size(), 1.0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.size()), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t e = r.begin(); e < r.end(); ++e) {
      constexpr int side = 4, raySide = 4;
      Pcg32 rng(mix64(seed ^ mix64(e * 0x9E3779B97F4A7C15ULL + 0xC105ED)), e);
      const Element& el = mesh.elements[e];
      double closed = 0.0, open = 0.0;
      for (int a = 0; a < side; ++a)
        for (int b = 0; b < side; ++b) {
          const double u = (a + rng.nextFloat()) / side, v = (b + rng.nextFloat()) / side;
          const auto [p, jacobian] = elementPoint(mesh, el, u, v);
          const Vec3 origin(p + margin * el.normal), normal(el.normal);
          int front = 0, back = 0;
          for (int i = 0; i < raySide; ++i)
            for (int j = 0; j < raySide; ++j) {
              const Vec2 s((i + rng.nextFloat()) / raySide, (j + rng.nextFloat()) / raySide);
              const Ray ray{origin, 0.0f, aroundNormal(sampleCosineHemisphere(s), normal), kInfinity};
              RayHit hit;
              if (!embree.intersect(ray, hit)) continue;
              if (embree.surface(ray, hit).frontFace) ++front;
              else ++back;
            }
          if (back == raySide * raySide) continue;  // buried: not part of the open view
          open += jacobian;
          closed += jacobian * front / double(raySide * raySide);
        }
      fraction[e] = open > 0.0 ? closed / open : 1.0;
    }
  });
  return fraction;
}

double restrictRowToOpenArea(std::span<float> row, double openFraction) {
  if (openFraction >= 1.0) return 1.0;
  if (openFraction <= 0.0) {
    std::fill(row.begin(), row.end(), 0.0f);
    return 0.0;
  }
  const double sum = std::accumulate(row.begin(), row.end(), 0.0);
  const double divisor = std::min(1.0, std::max(openFraction, sum));
  for (float& f : row) f = float(f / divisor);
  return divisor;
}

void restrictToOpenArea(FormFactorMatrix& f, std::span<const double> openFraction, std::span<double> area) {
  const std::vector<std::size_t> buried = buriedElements(openFraction);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, f.size()), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) area[i] *= restrictRow(f.row(i), openFraction[i], buried);
  });
}

std::unique_ptr<FormFactorMethod> restrictToOpenArea(std::unique_ptr<FormFactorMethod> method,
                                                     std::span<const double> openFraction) {
  return std::make_unique<OpenAreaRows>(std::move(method), openFraction);
}

}  // namespace penumbra
