#include "radiosity/render_integrators.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <variant>

#include "engine/rng.h"
#include "radiosity/display.h"
#include "radiosity/element_locator.h"
#include "raytrace/camera_sample.h"
#include "raytrace/embree_scene.h"

namespace penumbra {
namespace {

/// Per-vertex values of a solution over its mesh, and the way from a hit to them.
class SolutionView {
 public:
  SolutionView(SharedRadiosity solved, std::span<const DVec3> elementValues)
      : solved_(std::move(solved)), locator_(solved_->mesh), vertex_(vertexRadiosity(solved_->mesh, elementValues)) {}

  /// The interpolated value at a front-face hit on a meshed surface; false elsewhere.
  bool at(const SurfaceHit& hit, DVec3& value) const {
    if (!hit.frontFace) return false;  // one-sided patches: nothing leaves a back face
    const std::uint32_t e = locator_.elementAt(hit);
    if (e == ElementLocator::kNone) return false;
    value = glm::max(interpolateInElement(solved_->mesh, e, DVec3(hit.p), vertex_), DVec3(0.0));
    return true;
  }

 private:
  SharedRadiosity solved_;
  ElementLocator locator_;
  std::vector<DVec3> vertex_;
};

/// The scene's own solve, for renders that were given none.
Result<SharedRadiosity> solveForRender(const RenderContext& context, bool keepMatrix, Stats& stats) {
  RadiosityOptions options;
  options.settings = context.scene->radiosity;
  options.seed = context.settings.seed;
  options.keepMatrix = keepMatrix;
  options.showProgress = context.showProgress;
  options.cancel = context.cancel;
  Diagnostics diagnostics(Diagnostics::Reporting::AsTheyArise);
  Result<RadiosityResult> solved = solveRadiosity(*context.scene, options, diagnostics);
  diagnostics.flush();
  if (!solved) return Error{"radiosity pass: " + solved.error().message};
  for (const auto& [key, value] : solved->stats.entries()) stats.set("radiosity." + key, value);
  return SharedRadiosity(std::make_shared<const RadiosityResult>(std::move(solved.value())));
}

Status ensureSolved(SharedRadiosity& solved, const RenderContext& context, bool keepMatrix, Stats& stats) {
  if (solved) return {};
  Result<SharedRadiosity> made = solveForRender(context, keepMatrix, stats);
  if (!made) return made.error();
  solved = std::move(made.value());
  return {};
}

class RadiosityDisplayIntegrator final : public Integrator {
 public:
  explicit RadiosityDisplayIntegrator(SharedRadiosity solved) : solved_(std::move(solved)) {}
  const char* name() const override { return "radiosity"; }
  bool tracesSpecular() const override { return false; }

  Status prepare(const RenderContext& context, Stats& stats) override {
    if (Status s = ensureSolved(solved_, context, false, stats); !s) return s;
    // Southwell's ambient term stands in for the light not yet shot.
    const std::vector<DVec3> shown = displayRadiosity(solved_->system, solved_->solution);
    view_ = std::make_unique<SolutionView>(solved_, shown);
    stats.set("radiosity.elements_shown", std::int64_t(solved_->mesh.size()));
    return {};
  }

  void renderTile(const TileContext& tile, TileBuffer& out) const override {
    const RenderContext& context = *tile.render;
    const std::uint32_t width = std::uint32_t(context.scene->camera.width);
    const std::uint32_t spp = context.samplesPerPixel;
    const float toRadiance = 1.0f / kPi;
    for (int y = tile.rect.y0; y < tile.rect.y1; ++y)
      for (int x = tile.rect.x0; x < tile.rect.x1; ++x)
        for (std::uint32_t s = tile.sampleBegin; s < tile.sampleEnd; ++s) {
          PixelSampler sampler(context.sampler, context.settings.seed,
                               std::uint32_t(y) * width + std::uint32_t(x), s, spp);
          const CameraSample c = cameraSample(*context.camera, *context.filter, x, y, s, spp, sampler);
          RayHit hit;
          ++out.rays.primary;
          Rgb radiance(0.0f);
          DVec3 b;
          if (context.embree->intersect(c.ray, hit) && view_->at(context.embree->surface(c.ray, hit), b))
            radiance = Rgb(b) * toRadiance;
          out.film.addSample(x, y, radiance, c.filterWeight);
        }
  }

 private:
  SharedRadiosity solved_;
  std::unique_ptr<SolutionView> view_;
};

/// H_ind / pi at hits, from the solution's per-element H_ind = sum_j F_ij (B_j - E_j).
class RadiosityIndirect final : public IndirectDiffuse {
 public:
  explicit RadiosityIndirect(std::unique_ptr<SolutionView> view) : view_(std::move(view)) {}
  Rgb incidentRadiance(const SurfaceHit& hit) const override {
    DVec3 h;
    return view_->at(hit, h) ? Rgb(h / double(kPi)) : Rgb(0.0f);
  }

 private:
  std::unique_ptr<SolutionView> view_;
};

std::vector<DVec3> indirectIrradiance(const RadiosityResult& r) {
  if (!r.indirectIrradiance.empty()) return r.indirectIrradiance;  // the hierarchical solver's, from its links
  const std::size_t n = r.mesh.size();
  const FormFactorMatrix& f = *r.formFactors;
  std::vector<DVec3> bounced(n);
  for (std::size_t j = 0; j < n; ++j) bounced[j] = r.solution.radiosity[j] - r.system.emission[j];
  std::vector<DVec3> h(n, DVec3(0.0));
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& rows) {
    for (std::size_t i = rows.begin(); i != rows.end(); ++i) {
      const std::span<const float> row = f.row(i);
      DVec3 sum(0.0);
      for (std::size_t j = 0; j < n; ++j) sum += double(row[j]) * bounced[j];
      h[i] = sum;
    }
  });
  return h;
}

class HybridIntegrator final : public Integrator {
 public:
  explicit HybridIntegrator(SharedRadiosity solved) : solved_(std::move(solved)), whitted_(makeWhittedIntegrator()) {}
  const char* name() const override { return "hybrid"; }

  Status prepare(const RenderContext& context, Stats& stats) override {
    const auto start = std::chrono::steady_clock::now();
    // The hierarchical solver has no F but gives H_ind itself.
    const bool needsMatrix = context.scene->radiosity.solver != SolverKind::Hierarchical;
    if (Status s = ensureSolved(solved_, context, needsMatrix, stats); !s) return s;
    if (!solved_->formFactors && solved_->indirectIrradiance.empty())
      return Error{"the hybrid integrator needs the radiosity solution's form factors (solve with keepMatrix) or "
                   "its indirect irradiance (the hierarchical solver's)"};
    const std::vector<DVec3> h = indirectIrradiance(*solved_);
    indirect_ = std::make_unique<RadiosityIndirect>(std::make_unique<SolutionView>(solved_, h));
    stats.set("hybrid.indirect_seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    context_ = context;
    context_.indirectDiffuse = indirect_.get();
    return whitted_->prepare(context_, stats);
  }

  void renderTile(const TileContext& tile, TileBuffer& out) const override {
    whitted_->renderTile(TileContext{&context_, tile.rect, tile.sampleBegin, tile.sampleEnd}, out);
  }
  bool rendersInSamplePasses(const RenderSettings& settings) const override {
    return whitted_->rendersInSamplePasses(settings);
  }

 private:
  SharedRadiosity solved_;
  std::unique_ptr<Integrator> whitted_;
  std::unique_ptr<RadiosityIndirect> indirect_;
  RenderContext context_{};
};

}  // namespace

std::unique_ptr<Integrator> makeRadiosityDisplayIntegrator(SharedRadiosity solved) {
  return std::make_unique<RadiosityDisplayIntegrator>(std::move(solved));
}

std::unique_ptr<Integrator> makeHybridIntegrator(SharedRadiosity solved) {
  return std::make_unique<HybridIntegrator>(std::move(solved));
}

IntegratorFactory radiosityIntegratorFactory(SharedRadiosity solved) {
  return [solved](const std::string& name) -> Result<std::unique_ptr<Integrator>> {
    if (name == "radiosity") return Result<std::unique_ptr<Integrator>>(makeRadiosityDisplayIntegrator(solved));
    if (name == "hybrid") return Result<std::unique_ptr<Integrator>>(makeHybridIntegrator(solved));
    Result<std::unique_ptr<Integrator>> made = makeIntegrator(name);
    if (!made) return Error{made.error().message + ", radiosity, hybrid"};
    return made;
  };
}

Result<RenderOutput> renderRadiositySolution(const Scene& scene, SharedRadiosity solved, RenderOptions options) {
  options.settings.integrator = "radiosity";
  options.integratorFactory = radiosityIntegratorFactory(std::move(solved));
  return render(scene, options);
}

}  // namespace penumbra
