#pragma once
// The radiosity solution seen through the ray tracer: two integrators that
// raytrace cannot make itself (radiosity depends on raytrace, not the other
// way round), handed to render() through RenderOptions::integratorFactory.
//
// `radiosity`: primary rays only; at a front-face hit on a meshed surface the
// radiance is B/pi, B Gouraud-interpolated from the vertex radiosities
// (radiosity/display.h), black elsewhere. With the same samples, filter and
// seed as any render, so `penumbra radiosity -o` and `penumbra render
// --integrator radiosity` give the same image.
//
// `hybrid`: the two-pass method. Pass one is the radiosity solve; pass two is
// the Whitted ray tree, whose local illumination adds, in place of the
// ambient term, the indirect diffuse light of the solution:
//   L_out = L_e + (direct light, Whitted's shadow rays to the lights, Phong)
//         + rho(p) * H_ind(p) / pi  + mirror and refraction branches,
//   H_ind_i = sum_j F_ij (B_j - E_j)
// (irradiance from light that has bounced at least once: the total
// irradiance sum_j F_ij B_j less what arrives straight from emitters,
// sum_j F_ij E_j, which the shadow rays already count), area-averaged to the
// vertices and interpolated like B. radiosity/NOTES.md states the split.
#include <memory>

#include "radiosity/pipeline.h"
#include "raytrace/integrator.h"
#include "raytrace/renderer.h"

namespace penumbra {

/// A solution to show. Null: the integrator solves the scene itself in
/// prepare() with the scene's radiosity section (seed: the render's).
using SharedRadiosity = std::shared_ptr<const RadiosityResult>;

std::unique_ptr<Integrator> makeRadiosityDisplayIntegrator(SharedRadiosity solved = nullptr);
/// The hybrid needs H_ind: from F, which a given solution must have kept
/// (RadiosityOptions::keepMatrix), or from the hierarchical solver's links
/// (RadiosityResult::indirectIrradiance).
std::unique_ptr<Integrator> makeHybridIntegrator(SharedRadiosity solved = nullptr);

/// raytrace's makeIntegrator, plus "radiosity" and "hybrid" over `solved`
/// (or over their own solve when it is null).
IntegratorFactory radiosityIntegratorFactory(SharedRadiosity solved = nullptr);

/// The solution rendered through the scene's camera with render(): the image
/// of `penumbra radiosity -o`. `settings` give spp, filter and seed; the
/// integrator is forced to "radiosity".
Result<RenderOutput> renderRadiositySolution(const Scene& scene, SharedRadiosity solved, RenderOptions options);

}  // namespace penumbra
