// solveRadiosity(): the calls `penumbra radiosity` makes
// (tools/penumbra/radiosity_command.cpp), with the results as arrays.
#include "api/access.h"
#include "api/convert.h"
#include "engine/diagnostics.h"
#include "engine/setting_names.h"
#include "radiosity/pipeline.h"
#include "radiosity/render_integrators.h"

namespace penumbra::api {
namespace {

template <class Enum>
Status parseName(const std::string& name, const char* what, Enum& out) {
  if (name.empty()) return {};
  std::optional<Enum> e = parseSetting<Enum>(name);
  if (!e) return Status::error(std::string(what) + " \"" + name + "\": expected " + settingNameList<Enum>(" or "));
  out = *e;
  return {};
}

void push(std::vector<double>& v, const DVec3& x) { v.insert(v.end(), {x.x, x.y, x.z}); }
Vec3 arr(const DVec3& x) { return {x.x, x.y, x.z}; }

}  // namespace

Result<Radiosity> solveRadiosity(const Scene& scene, const RadiosityOptions& o) {
  return guarded([&]() -> Result<Radiosity> {
    const penumbra::Scene& s = Access::state(scene).scene;
    penumbra::RadiosityOptions options;
    options.settings = s.radiosity;
    if (Status st = parseName(o.formFactors, "formFactors", options.settings.formFactors); !st) return st;
    if (Status st = parseName(o.solver, "solver", options.settings.solver); !st) return st;
    if (o.tolerance >= 0.0) options.settings.tolerance = o.tolerance;
    if (o.maxIterations >= 0) options.settings.maxIterations = o.maxIterations;
    if (o.maxElementArea >= 0.0) options.settings.maxElementArea = o.maxElementArea;
    options.seed = o.seed >= 0 ? std::uint64_t(o.seed) : s.render.seed;
    options.keepMatrix = o.keepFormFactors;
    options.device = o.device == Device::Cuda ? "cuda" : "cpu";
    if (o.cancel) options.cancel = &Access::token(*o.cancel);
    if (o.progress) options.onIteration = [&](const IterationReport& r) { o.progress(r.iteration, r.residual); };
    Diagnostics diagnostics;
    penumbra::Result<RadiosityResult> solved = penumbra::solveRadiosity(s, options, diagnostics);
    if (!solved) return Status::error(solved.error().message);
    auto kept = std::make_shared<RadiosityResult>(std::move(solved.value()));
    const RadiosityResult& r = *kept;

    Radiosity out;
    for (std::size_t i = 0; i < r.mesh.size(); ++i) {
      const Element& e = r.mesh.elements[i];
      push(out.centres, e.centroid);
      push(out.normals, e.normal);
      out.areas.push_back(r.system.area[i]);
      out.patches.push_back(e.patch);
      push(out.radiosity, r.solution.radiosity[i]);
      push(out.emission, r.system.emission[i]);
      push(out.reflectance, r.system.reflectance[i]);
    }
      for (const IterationReport& report : r.solution.reports)
      out.history.push_back({report.iteration, report.residual, report.unshot, report.seconds});
    out.iterations = r.solution.iterations;
    out.residual = r.solution.residual;
    out.converged = r.solution.converged;
    out.partial = r.solution.cancelled;
    if (r.formFactors) {
      const EnergyBalance b = energyBalance(r.system, *r.formFactors, r.solution.radiosity);
      out.emitted = arr(b.emitted);
      out.absorbed = arr(b.absorbed);
      out.escaped = arr(b.escaped);
    }
    if (o.image) {
      penumbra::RenderOptions renderOptions;
      renderOptions.settings = s.render;
      renderOptions.showProgress = false;
      penumbra::Result<RenderOutput> shown = renderRadiositySolution(s, kept, renderOptions);
      if (!shown) return Status::error(shown.error().message);
      out.image = toApiImage(shown->image);
    }
    out.statsJson = r.stats.toJson();
    if (r.formFactors) out.impl_ = kept;
    return out;
  });
}

Result<std::vector<double>> Radiosity::formFactorRow(std::size_t i) const {
  if (!impl_) return Status::error("formFactorRow: the form factors were not kept; set RadiosityOptions::keepFormFactors");
  const FormFactorMatrix& f = *static_cast<const RadiosityResult*>(impl_.get())->formFactors;
  if (i >= f.size())
    return Status::error("formFactorRow(" + std::to_string(i) + "): there are " + std::to_string(f.size()) + " elements");
  std::vector<double> row(f.size());
  for (std::size_t j = 0; j < f.size(); ++j) row[j] = f(i, j);
  return row;
}

}  // namespace penumbra::api
