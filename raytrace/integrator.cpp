#include "raytrace/integrator.h"

namespace penumbra {

namespace {

struct IntegratorEntry {
  const char* name;
  std::unique_ptr<Integrator> (*make)();
};

// Each integrator of this library has a line here; radiosity/'s (radiosity,
// hybrid) come through RenderOptions::integratorFactory instead.
constexpr IntegratorEntry kIntegrators[] = {
    {"raycast", &makeRaycastIntegrator},
    {"whitted", &makeWhittedIntegrator},
    {"path", &makePathIntegrator},
};

}  // namespace

std::vector<std::string> integratorNames() {
  std::vector<std::string> names;
  for (const IntegratorEntry& e : kIntegrators) names.emplace_back(e.name);
  return names;
}

Result<std::unique_ptr<Integrator>> makeIntegrator(const std::string& name) {
  for (const IntegratorEntry& e : kIntegrators)
    if (name == e.name) return Result<std::unique_ptr<Integrator>>(e.make());
  std::string known;
  for (const IntegratorEntry& e : kIntegrators) known += std::string(known.empty() ? "" : ", ") + e.name;
  return Error{"unknown integrator \"" + name + "\"; known integrators: " + known};
}

}  // namespace penumbra
