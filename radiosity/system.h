#pragma once
// The radiosity equation, stated once for the whole module:
//
//     B_i = E_i + rho_i * sum_j F_ij B_j        (per RGB channel)
//
// B_i   radiosity of element i, the power per area leaving it (W/m^2);
// E_i   its emitted exitance, E = pi * L_e for a Lambertian emitter of
//       radiance L_e (front faces only);
// rho_i its diffuse reflectance, each channel in [0, 1];
// F_ij  the form factor: the fraction of the energy leaving i that arrives at
//       j (rows of F sum to at most 1, to 1 in a closed enclosure).
//
// The lecture writes B_k = E_k + rho_k sum_j B_j F_jk, with F_jk the fraction
// leaving j that arrives at k: the power that reaches k is sum_j B_j A_j F_jk,
// per area of k. Reciprocity, A_j F_jk = A_k F_kj, turns that into
// sum_j B_j F_kj: the same equation with the indices read the other way. All
// code here stores F_ij = F[i][j] in the first reading.
//
// The CPU reference works in double precision; F is stored in float (n^2 * 4
// bytes), with every entry accumulated in double before it is rounded.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/math.h"
#include "engine/scene.h"
#include "radiosity/mesher.h"

namespace penumbra {

struct RadiositySystem {
  std::vector<double> area;
  std::vector<DVec3> reflectance;  // rho
  std::vector<DVec3> emission;     // E = pi * L_e

  std::size_t size() const { return area.size(); }
};

/// rho, E and A of every element, from the scene's materials.
RadiositySystem makeSystem(const RadiosityMesh& mesh, const Scene& scene);

/// Dense row-major F; entry (i, j) is F_ij.
class FormFactorMatrix {
 public:
  FormFactorMatrix() = default;
  explicit FormFactorMatrix(std::size_t n) : n_(n), values_(n * n, 0.0f) {}

  std::size_t size() const { return n_; }
  float operator()(std::size_t i, std::size_t j) const { return values_[i * n_ + j]; }
  float& operator()(std::size_t i, std::size_t j) { return values_[i * n_ + j]; }
  std::span<float> row(std::size_t i) { return {values_.data() + i * n_, n_}; }
  std::span<const float> row(std::size_t i) const { return {values_.data() + i * n_, n_}; }

  static double bytesFor(std::size_t n) { return double(n) * double(n) * sizeof(float); }

 private:
  std::size_t n_ = 0;
  std::vector<float> values_;
};

/// The checks that run on every solve (and appear in --stats).
struct FormFactorChecks {
  /// max_ij |A_i F_ij - A_j F_ji| / max_ij A_i F_ij.
  double reciprocityError = 0.0;
  double minRowSum = 0.0;
  double maxRowSum = 0.0;
  std::size_t rowsAboveOne = 0;  // row sums above 1 + kRowSumSlack
  std::size_t negative = 0;
  std::size_t notFinite = 0;
  std::size_t nonzero = 0;

  static constexpr double kRowSumSlack = 1e-3;
};

FormFactorChecks checkFormFactors(const FormFactorMatrix& f, std::span<const double> area);

/// Power per channel: sum_i A_i E_i.
DVec3 emittedPower(const RadiositySystem& system);

}  // namespace penumbra
