// Ray casting with direct lighting: what the camera sees, lit by every light
// with shadows, and nothing after the first bounce.
//
//   setting        meaning here
//   spp            samples per pixel (a square number of strata)
//   lightSamples   shadow rays towards area lights per sample
//   filter         reconstruction filter and radius
//   seed           the root of every random number
//
// Camera rays go out in 16-ray packets, one per sample index over a 4x4
// pixel block, so neighbouring rays travel the BVH together; the shadow rays
// of the block towards each light go out as packets too.
#include "engine/rng.h"
#include "raytrace/area_lights.h"
#include "raytrace/camera_sample.h"
#include "raytrace/direct_lighting.h"
#include "raytrace/embree_scene.h"
#include "raytrace/integrator.h"

namespace penumbra {

namespace {

class RaycastIntegrator final : public Integrator {
 public:
  const char* name() const override { return "raycast"; }
  bool tracesSpecular() const override { return false; }
  void renderTile(const TileContext& tile, TileBuffer& out) const override;

 private:
  void renderBlock(const TileContext& tile, int bx, int by, TileBuffer& out) const;
};

void RaycastIntegrator::renderTile(const TileContext& tile, TileBuffer& out) const {
  const TileRect& r = tile.rect;
  for (int by = r.y0; by < r.y1; by += 4)
    for (int bx = r.x0; bx < r.x1; bx += 4) renderBlock(tile, bx, by, out);
}

void RaycastIntegrator::renderBlock(const TileContext& tile, int bx, int by, TileBuffer& out) const {
  const RenderContext& context = *tile.render;
  const TileRect& rect = tile.rect;
  const EmbreeScene& embree = *context.embree;
  const std::vector<Material>& materials = context.scene->materials;
  const int width = context.scene->camera.width;
  const PixelBlock block(bx, by, rect);
  const bool* inside = block.inside;

  for (std::uint32_t s = tile.sampleBegin; s < tile.sampleEnd; ++s) {
    CameraPacket camera(*context.camera, *context.filter, context.sampler, context.settings.seed, width, block,
                        s, context.samplesPerPixel);
    // The light samples draw from each sample's PCG stream, positioned after the camera's draws.
    Pcg32 rngs[16];
    for (int i = 0; i < 16; ++i) rngs[i] = camera.samplers[i].rng();
    const Ray* rays = camera.rays;
    RayHit hits[16];
    embree.intersect16(rays, inside, hits, Coherence::Coherent);
    out.rays.primary += std::uint64_t(block.lanes);

    Rgb radiance[16];
    ShadingPoint points[16];
    Material locals[16];  // the material with its diffuse reflectance at the hit (textures, checker)
    bool shade[16];
    for (int i = 0; i < 16; ++i) {
      radiance[i] = Rgb(0.0f);
      shade[i] = inside[i] && hits[i].hit();
      if (!shade[i]) continue;  // misses are black
      const SurfaceHit h = embree.surface(rays[i], hits[i]);
      const Material& m = materials[h.material];
      if (h.frontFace && m.isEmissive()) radiance[i] += m.emission;  // area lights seen directly
      locals[i] = m;
      locals[i].diffuse = m.diffuseAt(h.p, h.ng, h.uv, context.scene->textures);
      points[i] = makeShadingPoint(h, rays[i], locals[i]);
    }
    addDirectLighting16(context, points, shade, rngs, radiance, out.rays);

    for (int i = 0; i < 16; ++i)
      if (inside[i]) out.film.addSample(block.px[i], block.py[i], radiance[i], camera.weights[i]);
  }
}

}  // namespace

std::unique_ptr<Integrator> makeRaycastIntegrator() { return std::make_unique<RaycastIntegrator>(); }

}  // namespace penumbra
