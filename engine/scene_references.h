#pragma once
// What every back end relies on in a Scene: each index it holds points into
// its arrays, and each per-vertex or per-face array of a mesh matches the
// mesh. The scene loader builds scenes that hold this by construction; a
// scene assembled in code (an embedding program, a test) is checked here
// once, by the back ends' builders, instead of by each of them.
#include "engine/scene.h"
#include "engine/status.h"

namespace penumbra {

/// The first reference that points nowhere, named by its object, or ok.
Status checkSceneReferences(const Scene& scene);

}  // namespace penumbra
