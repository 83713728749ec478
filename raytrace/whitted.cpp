// Whitted's recursive ray tracer (1980): at every hit, local illumination
// (ambient, Lambert, normalised Phong) from every light with shadow rays,
// plus a reflected ray for mirrors and a refracted one for dielectrics,
// weighted by the Fresnel reflectance and transmittance: a binary ray tree
// per camera ray.
//
//   setting            meaning here
//   spp                camera rays per pixel, stratified and jittered
//   adaptiveThreshold  pixels whose samples' contrast exceeds it get
//                      kAdaptiveRounds times as many (0 = off)
//   maxDepth           reflections and refractions along a branch
//   minWeight          a branch whose accumulated weight is below it is cut
//   lightSamples       shadow rays per area light per hit (soft shadows)
//   ambient            constant ambient radiance, times the diffuse reflectance
//   fresnel            exact | schlick
//
// Shadow rays pass through transmissive surfaces, attenuated by the surface's
// transmission colour and Fresnel transmittance at each crossing and by
// Beer-Lambert absorption between crossings, but they are not refracted: the
// usual "transparent shadows" approximation. Light focused by glass
// (caustics) is not found; the path tracer finds it.
//
// Each tree is walked depth-first with an explicit fixed-size stack: no
// recursion and no heap per ray. Each node carries the stack of media its ray
// is inside (shading/media_stack.h), so nested dielectrics see the right
// pair of indices. The 16 trees of a 4x4 pixel block are walked in lockstep:
// every step pops one node from each lane's stack and traces those rays as
// one 16-ray packet, then their shadow rays as one packet per light sample
// (only blocked ones walk their crossings one by one). Each lane still visits
// its nodes in its own depth-first order and draws its random numbers in
// that order, so the image is the one a ray-at-a-time walk gives.
//
// The tree's rules (children, shadow rays, transparent shadows) are
// shading/whitted_tree.h's, which the GPU wavefront renderer shares.
#include <algorithm>
#include <new>

#include "engine/rng.h"
#include "raytrace/camera_sample.h"
#include "raytrace/direct_lighting.h"
#include "raytrace/embree_scene.h"
#include "raytrace/integrator.h"
#include "shading/dielectric.h"
#include "shading/media_stack.h"
#include "shading/whitted_tree.h"

namespace penumbra {

namespace {

/// The fields of a hit that shading/whitted_tree.h's rules read.
TreeSurface treeSurface(const SurfaceHit& h) { return {h.p, h.pError, h.ng, h.ns, h.material, h.frontFace}; }

struct TreeNode {
  Ray ray;
  Rgb weight;
  int depth;
  MediaStack media;
};

/// A stack slot left uninitialised until a node is pushed: constructing all
/// 64 nodes per camera ray would cost more than most trees.
union TreeSlot {
  TreeSlot() {}
  TreeNode node;
};

/// A material slot left unconstructed until a textured or checkered hit
/// needs its own copy; plain materials are shaded in place.
union MaterialSlot {
  MaterialSlot() {}
  Material material;
};

class WhittedIntegrator final : public Integrator {
 public:
  const char* name() const override { return "whitted"; }
  Status prepare(const RenderContext& context, Stats& stats) override;
  void renderTile(const TileContext& tile, TileBuffer& out) const override;
  /// Adaptive refinement judges a pixel by all of its first round of samples.
  bool rendersInSamplePasses(const RenderSettings& settings) const override {
    return settings.adaptiveThreshold == 0.0f;
  }

 private:
  // A block is 4x4 pixels, lane i at (i & 3, i >> 2) of it.
  static_assert(kPacketWidth == 4 * 4);
  struct Block {
    int px[kPacketWidth], py[kPacketWidth];
    bool inside[kPacketWidth];
  };
  /// The 16 lanes' ray trees: per lane a stack of nodes still to trace.
  struct Trees {
    TreeSlot stack[kPacketWidth][kWhittedMaxTreeDepth + 2];
    int size[kPacketWidth];
  };
  /// Traces sample `s` (of pattern `count`) for the active lanes and adds it to the film.
  void traceSamples(const RenderContext& context, const Block& block, const bool* active, std::uint32_t s,
                    std::uint32_t count, TileBuffer& out, Rgb* radiance, std::uint64_t* nodes) const;
  /// One lockstep step: shades node[i]'s hit for every lane with live[i],
  /// adds its light to radiance[i] and pushes its children onto the lane's stack.
  void shadeStep(const RenderContext& context, const TreeNode* node, const RayHit* hits, const bool* live,
                 Pcg32* rngs, Rgb* radiance, Trees& trees, RayCounters& rays) const;
  /// Local illumination of 16 points at once, each light's shadow rays as one packet.
  void localLight16(const RenderContext& context, const ShadingPoint* points, const bool* active, Pcg32* rngs,
                    Rgb* sums, RayCounters& rays) const;
  /// The fraction of light that crosses a shadow ray already known to be blocked: walks its crossings.
  Rgb crossings(const RenderContext& context, Vec3 origin, const Vec3& target, bool towardsPoint,
                RayCounters& rays) const;

  bool anyTransmissive_ = false;
};

Status WhittedIntegrator::prepare(const RenderContext& context, Stats& /*stats*/) {
  anyTransmissive_ = std::any_of(context.scene->materials.begin(), context.scene->materials.end(),
                                 [](const Material& m) { return m.hasTransmission(); });
  return {};
}

void WhittedIntegrator::renderTile(const TileContext& tile, TileBuffer& out) const {
  const RenderContext& context = *tile.render;
  const TileRect& r = tile.rect;
  const std::uint32_t spp = context.samplesPerPixel;
  const float threshold = context.settings.adaptiveThreshold;
  for (int by = r.y0; by < r.y1; by += 4)
    for (int bx = r.x0; bx < r.x1; bx += 4) {
      Block block;
      for (int i = 0; i < kPacketWidth; ++i) {
        block.px[i] = bx + (i & 3);
        block.py[i] = by + (i >> 2);
        block.inside[i] = r.contains(block.px[i], block.py[i]);
      }
      std::uint64_t nodes[kPacketWidth] = {};
      float lo[kPacketWidth], hi[kPacketWidth];
      std::fill(lo, lo + kPacketWidth, kInfinity);
      std::fill(hi, hi + kPacketWidth, 0.0f);
      Rgb radiance[kPacketWidth];
      for (std::uint32_t s = tile.sampleBegin; s < tile.sampleEnd; ++s) {
        traceSamples(context, block, block.inside, s, spp, out, radiance, nodes);
        for (int i = 0; i < kPacketWidth; ++i) {
          lo[i] = std::min(lo[i], luminance(radiance[i]));
          hi[i] = std::max(hi[i], luminance(radiance[i]));
        }
      }
      if (threshold > 0.0f) {
        // Mitchell's contrast (max - min) / (max + min) of the first round decides.
        bool refine[kPacketWidth];
        for (int i = 0; i < kPacketWidth; ++i) {
          refine[i] = block.inside[i] && hi[i] > 0.0f && (hi[i] - lo[i]) / (hi[i] + lo[i]) > threshold;
          out.rays.adaptivePixels += refine[i] ? 1 : 0;
        }
        if (std::any_of(refine, refine + kPacketWidth, [](bool b) { return b; }))
          for (std::uint32_t s = spp; s < spp * kWhittedAdaptiveRounds; ++s)
            traceSamples(context, block, refine, s, spp, out, radiance, nodes);
      }
      for (int i = 0; i < kPacketWidth; ++i) {
        if (!block.inside[i]) continue;
        // A pixel counts once, in its first pass; its nodes add up over the passes.
        out.rays.treePixels += tile.sampleBegin == 0 ? 1 : 0;
        out.rays.treeNodes += nodes[i];
        out.rays.treeMaxNodes = std::max(out.rays.treeMaxNodes, nodes[i]);
      }
    }
}

void WhittedIntegrator::traceSamples(const RenderContext& context, const Block& block, const bool* active,
                                     std::uint32_t s, std::uint32_t count, TileBuffer& out, Rgb* radiance,
                                     std::uint64_t* nodes) const {
  const std::uint32_t width = std::uint32_t(context.scene->camera.width);
  Pcg32 rngs[kPacketWidth];
  Ray rays[kPacketWidth];
  float weights[kPacketWidth] = {};
  int lanes = 0;
  for (int i = 0; i < kPacketWidth; ++i) {
    radiance[i] = Rgb(0.0f);
    if (!active[i]) continue;
    ++lanes;
    PixelSampler sampler(context.sampler, context.settings.seed,
                         std::uint32_t(block.py[i]) * width + std::uint32_t(block.px[i]), s, count);
    const CameraSample c =
        cameraSample(*context.camera, *context.filter, block.px[i], block.py[i], s % count, count, sampler);
    rngs[i] = sampler.rng();  // the light samples go on along the sample's PCG stream
    rays[i] = c.ray;
    weights[i] = c.filterWeight;
  }
  RayHit hits[kPacketWidth];
  context.embree->intersect16(rays, active, hits, Coherence::Coherent);
  out.rays.primary += std::uint64_t(lanes);

  // Trees is large but only its used slots are touched: no per-sample clearing.
  Trees trees;
  TreeNode node[kPacketWidth];  // default-initialised: every media stack starts empty
  bool live[kPacketWidth];
  for (int i = 0; i < kPacketWidth; ++i) {
    trees.size[i] = 0;
    live[i] = active[i];
    if (!live[i]) continue;
    // Field by field, leaving the empty media stack as it is: a value-initialised
    // MediaStack{} zeroes all its slots, a cost per camera ray that showed in the profile.
    node[i].ray = rays[i];
    node[i].weight = Rgb(1.0f);
    node[i].depth = 0;
  }
  Ray next[kPacketWidth];
  for (bool first = true;; first = false) {
    if (!first) {
      int traced = 0;
      for (int i = 0; i < kPacketWidth; ++i) {
        live[i] = trees.size[i] > 0;
        if (!live[i]) continue;
        node[i] = trees.stack[i][--trees.size[i]].node;
        next[i] = node[i].ray;
        ++traced;
      }
      if (traced == 0) break;
      context.embree->intersect16(next, live, hits, Coherence::Incoherent);
      out.rays.secondary += std::uint64_t(traced);
    }
    for (int i = 0; i < kPacketWidth; ++i) nodes[i] += live[i] ? 1 : 0;
    shadeStep(context, node, hits, live, rngs, radiance, trees, out.rays);
  }
  for (int i = 0; i < kPacketWidth; ++i)
    if (active[i]) out.film.addSample(block.px[i], block.py[i], radiance[i], weights[i]);
}

void WhittedIntegrator::shadeStep(const RenderContext& context, const TreeNode* node, const RayHit* hits,
                                  const bool* live, Pcg32* rngs, Rgb* radiance, Trees& trees,
                                  RayCounters& rays) const {
  const EmbreeScene& embree = *context.embree;
  const std::vector<Material>& materials = context.scene->materials;
  const RenderSettings& settings = context.settings;
  const int maxDepth = std::min(settings.maxDepth, kWhittedMaxTreeDepth);

  SurfaceHit surfaces[kPacketWidth];
  MaterialSlot locals[kPacketWidth];
  ShadingPoint points[kPacketWidth];
  Rgb weights[kPacketWidth];
  bool hit[kPacketWidth], lit[kPacketWidth];
  for (int i = 0; i < kPacketWidth; ++i) {
    hit[i] = live[i] && hits[i].hit();  // the background is black
    lit[i] = false;
    if (!hit[i]) continue;
    const TreeNode& n = node[i];
    const SurfaceHit& h = surfaces[i] = embree.surface(n.ray, hits[i]);
    const Material& m = materials[h.material];
    weights[i] = n.weight;
    const Rgb sigma = n.media.absorption();
    if (maxComponent(sigma) > 0.0f) {
      const float distance = h.t * glm::length(n.ray.direction);
      weights[i] *= beerLambert(sigma, distance);
    }
    if (h.frontFace && m.isEmissive()) radiance[i] += weights[i] * m.emission;
    if (!m.hasDiffuse() && !m.hasSpecular()) continue;
    // diffuseAt is the material's own diffuse without a texture or checker.
    const Material* shaded = &m;
    if (m.diffuseTexture >= 0 || m.checkerScale > 0.0f) {
      Material& local = *new (&locals[i].material) Material(m);
      local.diffuse = m.diffuseAt(h.p, h.ng, h.uv, context.scene->textures);
      shaded = &local;
    }
    points[i] = makeShadingPoint(h, n.ray, *shaded);
    lit[i] = true;
  }
  Rgb direct[kPacketWidth];
  localLight16(context, points, lit, rngs, direct, rays);

  for (int i = 0; i < kPacketWidth; ++i) {
    if (!hit[i]) continue;
    const TreeNode& n = node[i];
    const SurfaceHit& h = surfaces[i];
    const Material& m = materials[h.material];
    const Rgb weight = weights[i];
    if (lit[i]) {
      const Rgb ambient =
          context.indirectDiffuse ? context.indirectDiffuse->incidentRadiance(h) : Rgb(settings.ambient);
      radiance[i] += weight * (direct[i] + ambient * points[i].material->diffuse);
    }

    // Children are pushed only when both rules let them through; cuts are counted once per branch.
    TreeSlot* stack = trees.stack[i];
    int& size = trees.size[i];
    auto push = [&](const Ray& ray, const Rgb& w, int depth, const MediaStack& media) {
      if (maxComponent(w) <= 0.0f) return;
      if (depth > maxDepth) {
        ++rays.cutByDepth;
        return;
      }
      if (maxComponent(w) < settings.minWeight) {
        ++rays.cutByWeight;
        return;
      }
      stack[size++].node = TreeNode{ray, w, depth, media};
    };
    spawnWhittedChildren(treeSurface(h), m, n.ray.direction, weight, n.media, settings.fresnel,
                         [&](bool /*refracted*/, const Ray& ray, const Rgb& w, const MediaStack& media) {
                           push(ray, w, n.depth + 1, media);
                         });
  }
}

void WhittedIntegrator::localLight16(const RenderContext& context, const ShadingPoint* points, const bool* active,
                                     Pcg32* rngs, Rgb* sums, RayCounters& rays) const {
  for (int i = 0; i < kPacketWidth; ++i) sums[i] = Rgb(0.0f);
  if (!std::any_of(active, active + kPacketWidth, [](bool a) { return a; })) return;
  BlockedShadowLight throughGlass;
  if (anyTransmissive_)
    throughGlass = [&](const Ray& shadow, const Vec3& target, bool towardsPoint) {
      return crossings(context, shadow.origin, target, towardsPoint, rays);
    };
  addDirectLighting16(context, points, active, rngs, sums, rays, throughGlass);
}

Rgb WhittedIntegrator::crossings(const RenderContext& context, Vec3 origin, const Vec3& target, bool towardsPoint,
                                 RayCounters& rays) const {
  if (!anyTransmissive_) return Rgb(0.0f);
  const EmbreeScene& embree = *context.embree;
  return transparentShadow(origin, target, towardsPoint, context.scene->materials.data(), context.settings.fresnel,
                           [&](const Ray& ray, TreeSurface& surface) {
                             RayHit hit;
                             ++rays.shadow;
                             if (!embree.intersect(ray, hit)) return false;
                             surface = treeSurface(embree.surface(ray, hit));
                             return true;
                           });
}

}  // namespace

std::unique_ptr<Integrator> makeWhittedIntegrator() { return std::make_unique<WhittedIntegrator>(); }

}  // namespace penumbra
