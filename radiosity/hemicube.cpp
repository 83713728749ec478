// Cohen and Greenberg's hemicube (1985). Around element i's centroid, a unit
// hemicube: the top face (along the normal, R x R pixels) and four half side
// faces (R x R/2). Every other element is z-buffered into each face; a pixel
// showing element j adds its delta form factor to F_ij:
//     top face, image coordinates (u, v) in [-1, 1]^2:  dA / (pi (u^2 + v^2 + 1)^2)
//     side face, (u, h) in [-1, 1] x [0, 1]:           h dA / (pi (u^2 + h^2 + 1)^2)
// with dA = (2/R)^2. The table is normalised to sum to exactly 1, so rows of a
// closed enclosure sum to 1 however coarse R is (the unnormalised sum is
// within O(1/R^2) of 1).
//
// Known limits: the hemicube sees from one point, so F_ij is F from i's
// centroid, poor for near pairs with large i; elements covering few pixels
// alias. Elements seen from behind are drawn as occluders that receive nothing:
// the energy that hits a back face is lost, as it is for rays.
#include <algorithm>
#include <array>
#include <vector>

#include "radiosity/form_factors.h"
#include "radiosity/zbuffer.h"

namespace penumbra {
namespace {

constexpr std::uint32_t kBackFace = 0xFFFFFFFEu;
constexpr double kPiD = 3.14159265358979323846;

class HemicubeFormFactors final : public FormFactorMethod {
 public:
  HemicubeFormFactors(const RadiosityMesh& mesh, const FormFactorOptions& options)
      : mesh_(mesh), resolution_(options.hemicubeResolution) {
    const int r = resolution_, half = r / 2;
    const double dA = (2.0 / r) * (2.0 / r);
    topDelta_.resize(std::size_t(r) * r);
    sideDelta_.resize(std::size_t(r) * half);
    double sum = 0.0;
    for (int y = 0; y < r; ++y)
      for (int x = 0; x < r; ++x) {
        const double u = -1.0 + (x + 0.5) * 2.0 / r, v = -1.0 + (y + 0.5) * 2.0 / r;
        const double s = u * u + v * v + 1.0;
        sum += topDelta_[std::size_t(y) * r + x] = dA / (kPiD * s * s);
      }
    for (int y = 0; y < half; ++y)
      for (int x = 0; x < r; ++x) {
        const double u = -1.0 + (x + 0.5) * 2.0 / r, h = (y + 0.5) * 2.0 / r;
        const double s = u * u + h * h + 1.0;
        sum += 4.0 * (sideDelta_[std::size_t(y) * r + x] = h * dA / (kPiD * s * s));
      }
    unnormalisedSum_ = sum;
    for (double& d : topDelta_) d /= sum;
    for (double& d : sideDelta_) d /= sum;
    Bounds3 bounds;
    for (const DVec3& v : mesh.vertices) bounds.extend(Vec3(v));
    const double diagonal = bounds.empty() ? 1.0 : double(glm::length(bounds.upper - bounds.lower));
    nearDistance_ = 1e-7 * diagonal;
  }

  const char* name() const override { return "hemicube"; }

  void computeRow(std::size_t i, std::span<float> row, FormFactorCounters& counters) const override {
    const Element& ei = mesh_.elements[i];
    const DVec3 n = ei.normal;
    Vec3 tf, bf;
    orthonormalBasis(Vec3(n), tf, bf);
    const DVec3 t = glm::normalize(DVec3(tf));
    const DVec3 b = glm::normalize(glm::cross(n, t));
    std::vector<double> sums(mesh_.size(), 0.0);

    Frustum top;
    top.nearDistance = nearDistance_;
    ZBuffer topFace(resolution_, resolution_, top);
    // Camera axes (x, y, z) with the view along -z: right-handed, x cross y = z.
    render(topFace, i, ei.centroid, t, -b, -n);
    accumulate(topFace, topDelta_, sums);

    Frustum side;
    side.bottom = 0.0;
    side.nearDistance = nearDistance_;
    ZBuffer sideFace(resolution_, resolution_ / 2, side);
    for (const DVec3& view : {t, -t, b, -b}) {
      sideFace.clear();
      render(sideFace, i, ei.centroid, glm::cross(n, -view), n, -view);
      accumulate(sideFace, sideDelta_, sums);
    }
    for (std::size_t j = 0; j < row.size(); ++j) row[j] = float(sums[j]);
    row[i] = 0.0f;
    ++counters.hemicubes;
  }

  double unnormalisedSum() const { return unnormalisedSum_; }

 private:
  void render(ZBuffer& face, std::size_t i, const DVec3& eye, const DVec3& x, const DVec3& y, const DVec3& z) const {
    const DVec3& n = mesh_.elements[i].normal;
    std::array<DVec3, 4> camera;
    for (std::size_t j = 0; j < mesh_.size(); ++j) {
      if (j == i) continue;
      const Element& ej = mesh_.elements[j];
      bool anyAbove = false;
      for (std::uint32_t k = 0; k < ej.vertexCount; ++k) {
        const DVec3 d = mesh_.corner(ej, k) - eye;
        anyAbove |= glm::dot(d, n) > 0.0;
        camera[k] = DVec3(glm::dot(d, x), glm::dot(d, y), glm::dot(d, z));
      }
      if (!anyAbove) continue;  // wholly below the horizon
      const bool front = glm::dot(ej.normal, eye - ej.centroid) > 0.0;
      face.drawPolygon(std::span<const DVec3>(camera.data(), ej.vertexCount), front ? std::uint32_t(j) : kBackFace);
    }
  }

  static void accumulate(const ZBuffer& face, const std::vector<double>& delta, std::vector<double>& sums) {
    const std::span<const std::uint32_t> ids = face.ids();
    for (std::size_t p = 0; p < ids.size(); ++p)
      if (ids[p] < kBackFace) sums[ids[p]] += delta[p];
  }

  const RadiosityMesh& mesh_;
  int resolution_;
  std::vector<double> topDelta_;
  std::vector<double> sideDelta_;  // shared by the four side faces: by symmetry their tables are equal
  double unnormalisedSum_ = 0.0;
  double nearDistance_ = 1e-9;
};

}  // namespace

double hemicubeDeltaSum(int resolution) {
  FormFactorOptions options;
  options.hemicubeResolution = resolution;
  return HemicubeFormFactors(RadiosityMesh{}, options).unnormalisedSum();
}

std::unique_ptr<FormFactorMethod> makeHemicubeFormFactors(const RadiosityMesh& mesh, const FormFactorOptions& options) {
  return std::make_unique<HemicubeFormFactors>(mesh, options);
}

}  // namespace penumbra
