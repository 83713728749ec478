#pragma once
// What the device tests of radiosity's GPU paths share: skipping on a
// machine without a CUDA device, and the Cornell box they run on.
#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "cuda/device.h"
#include "engine/diagnostics.h"
#include "engine/scene_loader.h"

/// Skips the test, saying why, when no CUDA device is present.
#define SKIP_WITHOUT_CUDA_DEVICE()                                                                         \
  if (::penumbra::cuda::deviceCount() == 0)                                                                \
  GTEST_SKIP() << "no CUDA device: " << ::penumbra::cuda::deviceDescription(0)                             \
               << "; the device tests run on a machine with a GPU"

namespace penumbra::test {

/// scenes/cornell-box.json as shipped; a loading failure fails the test.
inline Scene cornellBox() {
  Diagnostics diagnostics;
  Result<Scene> scene = loadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell-box.json", diagnostics);
  EXPECT_TRUE(scene.ok()) << scene.error().message;
  return std::move(scene.value());
}

}  // namespace penumbra::test
