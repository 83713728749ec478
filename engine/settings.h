#pragma once
// The `render` and `radiosity` sections of a scene file. Command-line flags
// override them; the defaults here are the documented defaults. The names of
// the enumerations' values, as files and flags spell them, are
// engine/setting_names.h's.
#include <cstdint>
#include <optional>
#include <string>

namespace penumbra {

enum class FilterKind { Box, Tent, Gaussian, Mitchell };
/// The curves of engine/tonemap.h.
enum class ToneMap { Clamp, Reinhard, Aces };
/// The dielectric reflectance of shading/dielectric.h; one byte, as the GPU's scene view stores it.
enum class FresnelMode : unsigned char { Exact, Schlick };
/// The form-factor methods of radiosity/form_factors.h.
enum class FormFactorKind { Hemicube, Raycast, Analytic };
/// The linear solvers of radiosity/solver.h, and hierarchical radiosity (radiosity/hierarchical.h).
enum class SolverKind { Jacobi, GaussSeidel, Southwell, Hierarchical };
/// Where a pixel sample's numbers come from (raytrace/pixel_sampler.h): PCG
/// streams with uniform film positions, the same with stratified film
/// positions, or an Owen-scrambled, padded Sobol (0,2)-sequence.
enum class SamplerKind { Independent, Stratified, Sobol };

struct RenderSettings {
  int spp = 16;              // samples per pixel (stratified; rounded up to a square for stratification)
  int maxDepth = 8;          // bounces: 0 shows only what primary rays see
  std::uint64_t seed = 1;    // every random choice flows from it
  std::string integrator = "raycast";
  float minWeight = 0.001f;  // ray-tree branches below this throughput are not traced
  int lightSamples = 1;      // shadow rays per area light per shading point
  std::optional<SamplerKind> sampler;  // unset: the integrator's own (samplerOf)
  FilterKind filter = FilterKind::Gaussian;
  float filterRadius = 1.5f;  // pixels
  float exposure = 0.0f;      // stops, applied when writing display-referred images
  ToneMap toneMap = ToneMap::Clamp;  // for .png/.jpg
  float ambient = 0.0f;           // whitted: constant ambient radiance times the diffuse reflectance
  FresnelMode fresnel = FresnelMode::Exact;  // whitted
  float adaptiveThreshold = 0.0f;  // whitted: contrast above which a pixel gets more samples; 0 = off
};

/// The sampler a render takes: the one asked for, else the integrator's
/// default. `path` takes sobol, which reaches its error in less time
/// (bench/samplers.md); the others take stratified, the draws the GPU
/// wavefront makes, so that CPU and GPU images of raycast and whitted agree.
inline SamplerKind samplerOf(const RenderSettings& s) {
  if (s.sampler) return *s.sampler;
  return s.integrator == "path" ? SamplerKind::Sobol : SamplerKind::Stratified;
}

struct RadiositySettings {
  double maxElementArea = 0.0;   // scene units^2; 0 means "no subdivision by area"
  double maxElementEdge = 0.0;   // scene units; 0 means "no subdivision by edge length"
  double tessellationTolerance = 0.0;  // scene units, facets of curved solids; 0: relative (radiosity/mesher_solids.h)
  FormFactorKind formFactors = FormFactorKind::Hemicube;
  int hemicubeResolution = 256;  // pixels along the top face's edge
  // Hemicube only: split elements whose width exceeds this times the distance
  // to their nearest patches (radiosity/hemicube_subdivision.h); 0 means off.
  double hemicubeSubdivide = 0.0;
  int raycastSamples = 16;       // sample pairs per element pair
  SolverKind solver = SolverKind::Jacobi;
  double tolerance = 1e-4;       // relative residual at which to stop
  int maxIterations = 1000;
  // Adaptive subdivision (radiosity/adaptive.h): after a solve, elements whose
  // radiosity differs from a neighbour's by more than adaptiveThreshold times
  // the scene's mean reflected radiosity are split in four and the system
  // solved again, for at most adaptivePasses passes and maxElements elements.
  double adaptiveThreshold = 0.0;  // 0 means "no adaptive subdivision"
  int adaptivePasses = 3;
  int maxElements = 20000;
};

}  // namespace penumbra
