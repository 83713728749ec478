#include "radiosity/raycast_samples.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "engine/rng.h"
#include "radiosity/element_geometry.h"

namespace penumbra {

namespace {
constexpr double kPiD = 3.14159265358979323846;
}

RaycastSampler::RaycastSampler(const RadiosityMesh& mesh, int samplesPerPair, std::uint64_t seed)
    : mesh_(mesh),
      samples_(std::max(1, samplesPerPair)),
      side_(std::max(1, int(std::ceil(std::sqrt(double(std::max(1, samplesPerPair))))))),
      seed_(seed) {}

void RaycastSampler::pairSamples(std::size_t i, std::size_t j, Scratch& scratch,
                                 std::vector<RaycastSample>& out) const {
  out.clear();
  if (j == i) return;
  const Element& ei = mesh_.elements[i];
  const Element& ej = mesh_.elements[j];
  if (!straddles(j, ei)) return;
  const std::size_t s = std::size_t(samples_);
  scratch.from.resize(s);
  scratch.to.resize(s);
  scratch.order.resize(std::size_t(side_) * std::size_t(side_));
  Pcg32 rng(mix64(seed_ ^ mix64(i * 0x9E3779B97F4A7C15ULL + j)), 0x52AD);
  stratified(i, rng, side_, scratch.order, scratch.from);
  stratified(j, rng, side_, scratch.order, scratch.to);
  const double dA = ej.area / double(samples_);
  for (std::size_t k = 0; k < s; ++k) {
    const DVec3 d = scratch.to[k] - scratch.from[k];
    const double r2 = glm::dot(d, d);
    if (r2 <= 0.0) continue;
    const double r = std::sqrt(r2);
    const double cosI = glm::dot(ei.normal, d) / r;
    const double cosJ = -glm::dot(ej.normal, d) / r;
    if (cosI <= 0.0 || cosJ <= 0.0) continue;
    out.push_back({scratch.from[k], scratch.to[k], cosI * cosJ * dA / (kPiD * r2 + dA)});
  }
}

bool RaycastSampler::straddles(std::size_t j, const Element& ei) const {
  const Element& ej = mesh_.elements[j];
  for (std::uint32_t k = 0; k < ej.vertexCount; ++k)
    if (glm::dot(mesh_.corner(ej, k) - ei.centroid, ei.normal) > 0.0) return true;
  return false;
}

/// s points, one per stratum of a side x side grid over the unit square
/// (strata in a shuffled order, so pairs do not line up), mapped onto the element.
void RaycastSampler::stratified(std::size_t element, Pcg32& rng, int side, std::vector<int>& order,
                                std::vector<DVec3>& out) const {
  std::iota(order.begin(), order.end(), 0);
  for (std::size_t k = order.size(); k > 1; --k) std::swap(order[k - 1], order[rng.nextU32() % k]);
  for (std::size_t k = 0; k < out.size(); ++k) {
    const int cell = order[k];
    const double u = (cell % side + rng.nextFloat()) / side;
    const double v = (cell / side + rng.nextFloat()) / side;
    out[k] = sampleElement(mesh_, element, u, v);
  }
}

float sumVisibleContributions(std::span<const RaycastSample> samples, std::span<const std::uint8_t> visible) {
  double f = 0.0;
  for (std::size_t k = 0; k < samples.size(); ++k)
    if (visible[k]) f += samples[k].contribution;
  return float(f);
}

}  // namespace penumbra
