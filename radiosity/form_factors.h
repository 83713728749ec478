#pragma once
// Form factors F_ij between the elements of a RadiosityMesh (see system.h for
// the reading of the indices), by three methods a user picks between:
//
//   analytic  exact area-to-area factors of unoccluded pairs (the double
//             contour integral near, the point-to-polygon one averaged by
//             Gauss quadrature far); pairs that probe rays find partly
//             blocked are scaled by the visible share that visibility rays
//             from Gauss points measure.
//   hemicube  Cohen and Greenberg's hemicube at element i's centroid: five
//             z-buffered faces at a configurable resolution, precomputed
//             delta form factors. Known limits: a point estimate for the whole
//             of element i, and aliasing for elements that cover few pixels.
//   raycast   Wallace's area-to-differential-area estimate: jittered sample
//             pairs on both elements, a disk approximation per sample, and one
//             visibility ray per pair.
//
// Each method computes a row of F at a time, so the same code fills the dense
// matrix (rows in parallel) and feeds progressive refinement one row at a time.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "engine/settings.h"
#include "engine/status.h"
#include "radiosity/mesher.h"
#include "radiosity/system.h"

namespace penumbra {

/// Occlusion between two points in the scene, for the methods that trace rays.
class Visibility {
 public:
  virtual ~Visibility() = default;
  /// True when nothing blocks the segment from a to b, points on surfaces with
  /// unit normals aNormal and bNormal (each facing the other point): the ends
  /// are lifted off their surfaces so that grazing segments between
  /// neighbouring surfaces do not hit the surfaces they start and end on.
  virtual bool visible(const DVec3& a, const DVec3& aNormal, const DVec3& b, const DVec3& bNormal) const = 0;
};

/// What computing some rows cost; summed over rows.
struct FormFactorCounters {
  std::uint64_t rays = 0;           // visibility rays traced
  std::uint64_t pairsExact = 0;     // analytic: pairs integrated without occlusion
  std::uint64_t pairsWeighted = 0;  // analytic: pairs that fell back to visibility-weighted sampling
  std::uint64_t hemicubes = 0;      // hemicube: rows rasterised

  FormFactorCounters& operator+=(const FormFactorCounters& o) {
    rays += o.rays;
    pairsExact += o.pairsExact;
    pairsWeighted += o.pairsWeighted;
    hemicubes += o.hemicubes;
    return *this;
  }
};

struct FormFactorOptions {
  int hemicubeResolution = 256;  // pixels along the top face's edge; side faces are half as tall
  int raycastSamples = 16;       // raycast: sample pairs per element pair; analytic: visibility rays per point
  int quadratureOrder = 3;       // analytic: Gauss points per direction for occlusion probes and visible shares
  std::uint64_t seed = 1;
  /// Occlusion for analytic and raycast; null means "nothing is occluded"
  /// (convex or open scenes, and tests). The hemicube needs none.
  const Visibility* visibility = nullptr;

  static FormFactorOptions from(const RadiositySettings& s, std::uint64_t seed, const Visibility* visibility) {
    FormFactorOptions o;
    o.hemicubeResolution = s.hemicubeResolution;
    o.raycastSamples = s.raycastSamples;
    o.seed = seed;
    o.visibility = visibility;
    return o;
  }
};

class FormFactorMethod {
 public:
  virtual ~FormFactorMethod() = default;
  virtual const char* name() const = 0;
  /// Writes F_ij for every j into `row` (size n, F_ii = 0). Called from many
  /// threads at once for different i; must not throw.
  virtual void computeRow(std::size_t i, std::span<float> row, FormFactorCounters& counters) const = 0;
};

/// The method `kind` over `mesh` (which must outlive it); options it can not
/// work with (an odd hemicube resolution, no raycast samples) give an Error.
Result<std::unique_ptr<FormFactorMethod>> makeFormFactorMethod(FormFactorKind kind, const RadiosityMesh& mesh,
                                                               const FormFactorOptions& options);

std::unique_ptr<FormFactorMethod> makeAnalyticFormFactors(const RadiosityMesh& mesh, const FormFactorOptions& options);
std::unique_ptr<FormFactorMethod> makeHemicubeFormFactors(const RadiosityMesh& mesh, const FormFactorOptions& options);
std::unique_ptr<FormFactorMethod> makeRaycastFormFactors(const RadiosityMesh& mesh, const FormFactorOptions& options);

/// The hemicube's delta form factors at `resolution` summed before they are
/// normalised to 1: 1 minus this is the table's discretisation error, which
/// the normalisation spreads over every row.
double hemicubeDeltaSum(int resolution);

/// Every row, in parallel with TBB; `rowsDone` (when set) hears of every row once.
FormFactorMatrix computeFormFactorMatrix(const FormFactorMethod& method, std::size_t n, FormFactorCounters& counters,
                                         const WorkDone& rowsDone = {});

/// Patch-to-patch form factor from element ones: F_PQ = sum_{i in P} A_i sum_{j in Q} F_ij / A_P.
double patchFormFactor(const RadiosityMesh& mesh, const FormFactorMatrix& f, std::size_t p, std::size_t q);

}  // namespace penumbra
