#pragma once
// What the API's sources share and its users never see: the engine's objects
// behind the public handles.
#include <atomic>
#include <memory>
#include <string>

#include "api/penumbra.h"
#include "engine/cancel.h"
#include "engine/scene.h"

namespace penumbra::api {

struct SceneState {
  penumbra::Scene scene;
  std::string warnings;
};

struct Access {
  static const SceneState& state(const Scene& s) { return *static_cast<const SceneState*>(s.impl_.get()); }
  static Scene wrap(std::shared_ptr<const SceneState> state) {
    Scene s;
    s.impl_ = std::move(state);
    return s;
  }
  static const penumbra::CancelToken& token(const CancelToken& t) {
    return *static_cast<const penumbra::CancelToken*>(t.state_.get());
  }
};

/// Runs `work`, turning any exception that escapes the engine into a Status.
template <class F>
auto guarded(F&& work) -> decltype(work()) {
  try {
    return work();
  } catch (const std::exception& e) {
    return Status::error(std::string("penumbra: internal error: ") + e.what());
  } catch (...) {
    return Status::error("penumbra: internal error");
  }
}

}  // namespace penumbra::api
