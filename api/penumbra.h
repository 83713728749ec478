#pragma once
// Penumbra's public C++ API, installed as <penumbra/penumbra.h>: scenes from
// files or built in memory, renders into float images in memory, radiosity
// solutions as arrays. It includes no other Penumbra header and hands out no
// internal type, so that it can stay stable while the engine changes; it is
// semantically versioned (PENUMBRA_API_VERSION_*). No exception crosses it:
// every call that can fail returns a Status or a Result.
//
// Threads: a Scene is immutable once built and may be rendered or solved
// from several threads at once; several scenes may live in one process.
// A SceneBuilder, a CancelToken's owner and the results belong to whoever
// holds them (no internal locking), except CancelToken::cancel(), which may
// be called from any thread or from a signal handler.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#define PENUMBRA_API_VERSION_MAJOR 0
#define PENUMBRA_API_VERSION_MINOR 2
#define PENUMBRA_API_VERSION_PATCH 0
#define PENUMBRA_API_VERSION "0.2.0"

#if defined(PENUMBRA_API_STATIC)
#define PENUMBRA_API
#elif defined(PENUMBRA_API_BUILDING)
#define PENUMBRA_API __attribute__((visibility("default")))
#else
#define PENUMBRA_API
#endif

namespace penumbra::api {

/// The library's version at run time, "MAJOR.MINOR.PATCH"; equal to
/// PENUMBRA_API_VERSION when the program runs against the library it was built with.
PENUMBRA_API const char* version();

/// Success, or one message saying what is wrong (the scene loader's, with
/// file:line:col where there is a file).
class Status {
 public:
  Status() = default;
  static Status error(std::string message) { return Status(std::move(message)); }
  bool ok() const { return !failed_; }
  explicit operator bool() const { return ok(); }
  const std::string& message() const { return message_; }

 private:
  explicit Status(std::string message) : message_(std::move(message)), failed_(true) {}
  std::string message_;
  bool failed_ = false;
};

/// A value, or the Status saying why there is none.
template <class T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}
  Result(Status status) : status_(std::move(status)) {}
  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  const Status& status() const { return status_; }
  const std::string& message() const { return status_.message(); }
  T& value() { return *value_; }
  const T& value() const { return *value_; }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }

 private:
  std::optional<T> value_;
  Status status_;
};

using Vec3 = std::array<double, 3>;

/// A request to stop a render or a solve early; copies share one request.
class PENUMBRA_API CancelToken {
 public:
  CancelToken();
  /// Async-signal-safe.
  void cancel() const;
  bool cancelled() const;

 private:
  friend struct Access;
  std::shared_ptr<void> state_;
};

/// A scene ready to render or solve. Copies share the same immutable scene.
class PENUMBRA_API Scene {
 public:
  /// Reads a scene file (docs/scene-format.md); `overrides` are the CLI's
  /// `--set KEY=VALUE` assignments, applied in order.
  static Result<Scene> load(const std::string& file, const std::vector<std::string>& overrides = {});
  /// Parses scene JSON held in memory; messages name `nameForMessages`, and
  /// relative mesh paths resolve against its folder.
  static Result<Scene> parse(const std::string& json, const std::string& nameForMessages = "scene.json",
                             const std::vector<std::string>& overrides = {});

  int width() const;
  int height() const;
  /// The loader's warnings, one a line ("" when none).
  const std::string& warnings() const;

 private:
  friend struct Access;
  std::shared_ptr<const void> impl_;
};

/// A scene built in memory: the same document a scene file holds, checked by
/// the same loader when built, so that its messages are the loader's.
class PENUMBRA_API SceneBuilder {
 public:
  SceneBuilder();
  ~SceneBuilder();
  SceneBuilder(const SceneBuilder&);
  SceneBuilder& operator=(const SceneBuilder&);

  SceneBuilder& camera(const Vec3& eye, const Vec3& lookAt, const Vec3& up, double fovYDegrees, int width, int height);
  /// Sets one key as the CLI's --set does: "render.spp" with "16",
  /// "render.integrator" with "path" (JSON text, or a string when it is not JSON).
  SceneBuilder& set(const std::string& key, const std::string& value);
  SceneBuilder& material(const std::string& name, const Vec3& diffuse, const Vec3& emission = {0, 0, 0});
  /// Any material of the format, as its JSON object.
  SceneBuilder& materialJson(const std::string& name, const std::string& json);
  /// A quad or polygon: vertices x0,y0,z0,x1,... counter-clockwise seen from the front.
  SceneBuilder& polygon(const std::string& name, const std::string& material, std::span<const double> xyz);
  SceneBuilder& sphere(const std::string& name, const std::string& material, const Vec3& center, double radius);
  SceneBuilder& box(const std::string& name, const std::string& material, const Vec3& min, const Vec3& max);
  /// Any object of the format as its JSON object: cylinders, cones, planes,
  /// groups with transforms, CSG trees ({"type": "csg", "op": ..., "children": [...]}).
  SceneBuilder& objectJson(const std::string& json);
  /// A triangle mesh: positions x0,y0,z0,x1,...; three indices per triangle,
  /// counter-clockwise seen from the front.
  SceneBuilder& mesh(const std::string& name, const std::string& material, std::span<const float> positions,
                     std::span<const std::uint32_t> indices);
  SceneBuilder& pointLight(const std::string& name, const Vec3& position, const Vec3& intensity);
  /// Any light of the format as its JSON object.
  SceneBuilder& lightJson(const std::string& json);

  /// Checks and builds the scene; a mistake in any call above is reported here.
  Result<Scene> build() const;
  /// The scene file this builder describes (meshes are not part of it).
  std::string json() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

enum class Device { Cpu, Cuda };

struct RenderOptions {
  /// Empty or negative: the scene's render settings.
  std::string integrator;  // raycast, whitted, path, radiosity, hybrid
  int spp = 0;
  int maxDepth = -1;
  std::int64_t seed = -1;
  /// AOV layers, comma-separated as the CLI's --aov: e.g. "albedo,normal,depth".
  std::string aovs;
  int threads = 0;  // 0: every core
  Device device = Device::Cpu;
  /// Stop after the sample pass that reaches this many seconds (0: no limit).
  double timeLimitSeconds = 0.0;
  /// Called from worker threads with the fraction done in [0, 1]; must be thread-safe.
  std::function<void(double fraction)> progress;
  /// Once cancelled, the render stops at the next tile (Device::Cuda: before the next wave of
  /// samples) and returns what is done, marked partial.
  std::optional<CancelToken> cancel;
};

struct Layer {
  std::string name;
  int channels = 0;
  std::vector<float> pixels;  // row-major, row 0 at the top, `channels` floats a pixel
};

struct Image {
  int width = 0;
  int height = 0;
  std::vector<float> rgb;  // linear radiance, row-major, row 0 at the top, 3 floats a pixel
  std::vector<Layer> aovs;
  bool partial = false;       // cancelled or stopped by the time limit
  std::uint32_t samples = 0;  // samples every pixel has
  std::string statsJson;      // the figures `penumbra render --stats` writes
  /// The AOV layer called `name`, or null.
  const Layer* layer(const std::string& name) const {
    for (const Layer& l : aovs)
      if (l.name == name) return &l;
    return nullptr;
  }
};

/// The scene's camera view, as `penumbra render` computes it: the same
/// scene, settings and seed give the same pixels bit for bit.
PENUMBRA_API Result<Image> render(const Scene& scene, const RenderOptions& options = {});

struct RadiosityOptions {
  /// Empty or negative: the scene's radiosity settings.
  std::string formFactors;  // analytic, hemicube, raycast
  std::string solver;       // jacobi, gauss-seidel, southwell
  double tolerance = -1.0;
  int maxIterations = -1;
  double maxElementArea = -1.0;
  std::int64_t seed = -1;  // default: the scene's render.seed
  Device device = Device::Cpu;
  /// Keep the dense form-factor matrix so that Radiosity::formFactorRow works.
  bool keepFormFactors = false;
  /// Render the solution as the camera sees it into Radiosity::image.
  bool image = false;
  /// Called after every iteration with its number and relative residual.
  std::function<void(int iteration, double residual)> progress;
  /// Once cancelled, the solver stops after the current iteration; the result holds that iterate.
  std::optional<CancelToken> cancel;
};

/// One reported solver iteration (the CLI's --report row).
struct Iteration {
  int iteration = 0;
  double residual = 0.0;  // relative residual ||B - E - rho F B|| / ||B||
  double unshot = 0.0;    // southwell's unshot power; NaN for the other solvers
  double seconds = 0.0;   // since the solve began
};

struct PENUMBRA_API Radiosity {
  /// Per element, 3 doubles each: centre, unit normal, radiosity B (W/m^2
  /// per channel when the scene is in metres), emission E, reflectance rho.
  std::vector<double> centres, normals, radiosity, emission, reflectance;
  std::vector<double> areas;
  std::vector<std::uint32_t> patches;  // the scene patch each element was split from
  std::vector<Iteration> history;      // every reported iteration, in order
  int iterations = 0;
  double residual = 0.0;
  bool converged = false;
  bool partial = false;  // cancelled
  /// Power per channel: emitted = absorbed + escaped for an exact solve (needs keepFormFactors).
  Vec3 emitted{}, absorbed{}, escaped{};
  std::optional<Image> image;
  std::string statsJson;
  std::size_t size() const { return areas.size(); }
  /// Row i of F (F_ij for every j), when keepFormFactors was set.
  Result<std::vector<double>> formFactorRow(std::size_t i) const;

  /// The solve's own objects (the form factors kept); not for callers.
  std::shared_ptr<const void> impl_;
};

/// Mesh, form factors and solve, as `penumbra radiosity` does them.
PENUMBRA_API Result<Radiosity> solveRadiosity(const Scene& scene, const RadiosityOptions& options = {});

}  // namespace penumbra::api
