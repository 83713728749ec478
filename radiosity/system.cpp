#include "radiosity/system.h"

#include "engine/material.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace penumbra {

RadiositySystem makeSystem(const RadiosityMesh& mesh, const Scene& scene) {
  RadiositySystem s;
  s.area.reserve(mesh.size());
  for (const Element& e : mesh.elements) {
    const Material& m = scene.materials[e.material];
    s.area.push_back(e.area);
    // A checkerboard's element reflects the mean of its two colours, not its first.
    s.reflectance.push_back(DVec3(glm::clamp(meanReflectance(m, scene.textures), Rgb(0.0f), Rgb(1.0f))));
    s.emission.push_back(double(kPi) * DVec3(m.emission));
  }
  return s;
}

FormFactorChecks checkFormFactors(const FormFactorMatrix& f, std::span<const double> area) {
  FormFactorChecks c;
  const std::size_t n = f.size();
  c.minRowSum = n ? std::numeric_limits<double>::infinity() : 0.0;
  double largestTransfer = 0.0;
  double largestAsymmetry = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double sum = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      const double fij = f(i, j);
      if (!std::isfinite(fij)) {
        ++c.notFinite;
        continue;
      }
      if (fij < 0.0) ++c.negative;
      if (fij != 0.0) ++c.nonzero;
      sum += fij;
      largestTransfer = std::max(largestTransfer, area[i] * fij);
      if (j > i) {
        const double fji = f(j, i);
        if (std::isfinite(fji)) largestAsymmetry = std::max(largestAsymmetry, std::abs(area[i] * fij - area[j] * fji));
      }
    }
    c.minRowSum = std::min(c.minRowSum, sum);
    c.maxRowSum = std::max(c.maxRowSum, sum);
    if (sum > 1.0 + FormFactorChecks::kRowSumSlack) ++c.rowsAboveOne;
  }
  c.reciprocityError = largestTransfer > 0.0 ? largestAsymmetry / largestTransfer : 0.0;
  return c;
}

DVec3 emittedPower(const RadiositySystem& system) {
  DVec3 p(0.0);
  for (std::size_t i = 0; i < system.size(); ++i) p += system.area[i] * system.emission[i];
  return p;
}

}  // namespace penumbra
