#pragma once
// Visibility for the form-factor methods, traced with the ray tracer's
// EmbreeScene: the same geometry the renderer sees, including analytic
// shapes that the radiosity mesh skips.
#include <memory>

#include "engine/scene.h"
#include "engine/status.h"
#include "radiosity/form_factors.h"

namespace penumbra {

class EmbreeScene;

class EmbreeVisibility final : public Visibility {
 public:
  /// Builds the Embree scene; `scene` must outlive the result.
  static Result<std::unique_ptr<EmbreeVisibility>> build(const Scene& scene);
  ~EmbreeVisibility() override;

  /// Each end is lifted along its normal by 1e-5 of the scene's diagonal and
  /// the segment is shortened by the same margin (at least 1e-4 of its length).
  bool visible(const DVec3& a, const DVec3& aNormal, const DVec3& b, const DVec3& bNormal) const override;
  const EmbreeScene& embree() const { return *embree_; }
  double margin() const { return margin_; }

 private:
  EmbreeVisibility(std::unique_ptr<EmbreeScene> embree, double margin);
  std::unique_ptr<EmbreeScene> embree_;
  double margin_;
};

}  // namespace penumbra
