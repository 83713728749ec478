#include "radiosity/form_factors.h"

#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include "engine/setting_names.h"

namespace penumbra {

Result<std::unique_ptr<FormFactorMethod>> makeFormFactorMethod(FormFactorKind kind, const RadiosityMesh& mesh,
                                                               const FormFactorOptions& options) {
  switch (kind) {
    case FormFactorKind::Analytic: return makeAnalyticFormFactors(mesh, options);
    case FormFactorKind::Hemicube:
      if (options.hemicubeResolution < 2 || options.hemicubeResolution % 2 != 0)
        return Error{"hemicube resolution " + std::to_string(options.hemicubeResolution) +
                     " is not usable; give an even number of pixels of at least 2 (256 is the default)"};
      return makeHemicubeFormFactors(mesh, options);
    case FormFactorKind::Raycast:
      if (options.raycastSamples < 1)
        return Error{"raycast samples must be at least 1, not " + std::to_string(options.raycastSamples)};
      return makeRaycastFormFactors(mesh, options);
  }
  // Only a number cast to FormFactorKind gets here.
  return Error{"unknown form-factor method " + std::to_string(int(kind)) + "; use " +
               settingNameList<FormFactorKind>(" or ")};
}

FormFactorMatrix computeFormFactorMatrix(const FormFactorMethod& method, std::size_t n, FormFactorCounters& counters,
                                         const WorkDone& rowsDone) {
  FormFactorMatrix f(n);
  tbb::combinable<FormFactorCounters> perThread;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1), [&](const tbb::blocked_range<std::size_t>& rows) {
    FormFactorCounters& local = perThread.local();
    for (std::size_t i = rows.begin(); i != rows.end(); ++i) method.computeRow(i, f.row(i), local);
    if (rowsDone) rowsDone(rows.size());
  });
  perThread.combine_each([&](const FormFactorCounters& c) { counters += c; });
  return f;
}

double patchFormFactor(const RadiosityMesh& mesh, const FormFactorMatrix& f, std::size_t p, std::size_t q) {
  const Patch& from = mesh.patches[p];
  const Patch& to = mesh.patches[q];
  double transfer = 0.0;
  for (std::uint32_t i = from.firstElement; i < from.firstElement + from.elementCount; ++i) {
    double sum = 0.0;
    for (std::uint32_t j = to.firstElement; j < to.firstElement + to.elementCount; ++j) sum += f(i, j);
    transfer += mesh.elements[i].area * sum;
  }
  return transfer / from.area;
}

}  // namespace penumbra
