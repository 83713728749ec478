#include "radiosity/checkpoint.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include "engine/setting_names.h"

namespace penumbra {

namespace {

static_assert(sizeof(DVec3) == 3 * sizeof(double), "B is written as it lies in memory");

constexpr std::string_view kKind = "radiosity";
constexpr std::string_view kFix = "solve again without --resume";

/// Round-trip exact, so that the same value always reads the same.
std::string exact(double value) { return fmt::format("{:.17g}", value); }

bool parseWhole(const std::string* text, std::uint64_t& out) {
  if (!text) return false;
  const auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), out);
  return ec == std::errc() && end == text->data() + text->size();
}

}  // namespace

CheckpointIdentity radiosityIdentity(const RadiositySettings& s, std::uint64_t seed) {
  return {
      {"radiosity.form_factors", std::string(settingName(s.formFactors))},
      {"radiosity.solver", std::string(settingName(s.solver))},
      {"radiosity.max_element_area", exact(s.maxElementArea)},
      {"radiosity.max_element_edge", exact(s.maxElementEdge)},
      {"radiosity.tessellation_tolerance", exact(s.tessellationTolerance)},
      {"radiosity.hemicube_resolution", std::to_string(s.hemicubeResolution)},
      {"radiosity.hemicube_subdivide", exact(s.hemicubeSubdivide)},
      {"radiosity.raycast_samples", std::to_string(s.raycastSamples)},
      {"radiosity.adaptive_threshold", exact(s.adaptiveThreshold)},
      {"radiosity.adaptive_passes", std::to_string(s.adaptivePasses)},
      {"radiosity.max_elements", std::to_string(s.maxElements)},
      {"seed", std::to_string(seed)},
  };
}

Status checkSameSolve(const CheckpointIdentity& checkpoint, const CheckpointIdentity& now) {
  return compareIdentities(checkpoint, now, "solve",
                           "Give the scene and the flags of the interrupted solve, or solve again without --resume");
}

namespace {

void putReports(PayloadWriter& payload, std::span<const IterationReport> reports) {
  for (const IterationReport& r : reports) {
    payload.put(std::int64_t(r.iteration));
    payload.put(r.residual);
    payload.put(r.unshot);
    payload.put(r.seconds);
  }
}

bool getReports(PayloadReader& payload, std::vector<IterationReport>& reports) {
  for (IterationReport& r : reports) {
    std::int64_t at = 0;
    if (!payload.get(at) || !payload.get(r.residual) || !payload.get(r.unshot) || !payload.get(r.seconds)) return false;
    r.iteration = int(at);
  }
  return true;
}

/// A node count and that many B, the count checked against what is left of the payload first.
bool getVectors(PayloadReader& payload, std::vector<DVec3>& out, std::size_t bytesLeft) {
  std::uint64_t n = 0;
  if (!payload.get(n) || n > bytesLeft / sizeof(DVec3)) return false;
  out.resize(n);
  return payload.getArray(std::span(out));
}

bool finite(std::span<const DVec3> values) {
  for (const DVec3& b : values)
    if (!std::isfinite(b.x) || !std::isfinite(b.y) || !std::isfinite(b.z)) return false;
  return true;
}

}  // namespace

Status writeRadiosityCheckpoint(const std::filesystem::path& file, const CheckpointIdentity& identity,
                                SolverKind solver, const SolveStateView& state) {
  CheckpointFile out;
  out.identity = identity;
  const bool unshot = !state.unshot.empty();
  out.fields = {{"solver", std::string(settingName(solver))},
                {"elements", std::to_string(state.radiosity.size())},
                {"iteration", std::to_string(state.iteration)},
                {"seconds", exact(state.seconds)},
                {"reports", std::to_string(state.reports.size())},
                {"unshot", unshot ? "1" : "0"}};
  PayloadWriter payload;
  payload.putArray(state.radiosity);
  if (unshot) payload.putArray(state.unshot);
  putReports(payload, state.reports);
  out.payload = payload.take();
  return writeCheckpointFile(file, kKind, kRadiosityCheckpointVersion, out);
}

Status writeRadiosityCheckpoint(const std::filesystem::path& file, const CheckpointIdentity& identity,
                                const HierarchicalState& state) {
  CheckpointFile out;
  out.identity = identity;
  out.fields = {{"solver", std::string(settingName(SolverKind::Hierarchical))},
                {"iteration", std::to_string(state.iteration)},
                {"seconds", exact(state.seconds)},
                {"reports", std::to_string(state.reports.size())},
                {"passes", std::to_string(state.passes.size())},
                {"pass_done", state.lastPassDone ? "1" : "0"},
                {"shape", fmt::format("{:016x}", state.shape)}};
  PayloadWriter payload;
  for (const std::vector<DVec3>& b : state.passes) {
    payload.put(std::uint64_t(b.size()));
    payload.putArray(std::span(b));
  }
  payload.put(std::uint64_t(state.irradiance.size()));
  payload.putArray(std::span(state.irradiance));
  putReports(payload, state.reports);
  out.payload = payload.take();
  return writeCheckpointFile(file, kKind, kRadiosityCheckpointVersion, out);
}

Result<RadiosityCheckpoint> readRadiosityCheckpoint(const std::filesystem::path& file) {
  Result<CheckpointFile> read = readCheckpointFile(file, kKind, kRadiosityCheckpointVersion, kFix);
  if (!read) return read.error();
  const CheckpointFile& in = read.value();
  const auto refuse = [&](const std::string& why) {
    return Error{fmt::format("'{}': the checkpoint is corrupt ({}); {}", file.string(), why, kFix)};
  };
  RadiosityCheckpoint checkpoint;
  checkpoint.identity = in.identity;
  std::uint64_t iteration = 0, reports = 0;
  if (!in.field("solver") || !parseWhole(in.field("iteration"), iteration) ||
      !parseWhole(in.field("reports"), reports) || !in.field("seconds"))
    return refuse("its header lacks the solver, the iteration, the seconds or the reports");
  const std::optional<SolverKind> solver = parseSetting<SolverKind>(*in.field("solver"));
  if (!solver) return refuse("an unknown solver '" + *in.field("solver") + "'");
  checkpoint.solver = *in.field("solver");
  if (iteration > std::uint64_t(std::numeric_limits<int>::max())) return refuse("an iteration out of range");
  double seconds = 0.0;
  try {
    seconds = std::stod(*in.field("seconds"));
  } catch (...) {
    return refuse("seconds that are not a number");
  }
  const std::uint64_t perReport = sizeof(std::int64_t) + 3 * sizeof(double);
  if (reports > in.payload.size() / perReport) return refuse("more report rows than its payload holds");

  if (*solver == SolverKind::Hierarchical) {
    std::uint64_t passes = 0, done = 0;
    HierarchicalState& h = checkpoint.hierarchical;
    const std::string* shape = in.field("shape");
    if (!parseWhole(in.field("passes"), passes) || !parseWhole(in.field("pass_done"), done) || done > 1 || !shape ||
        shape->size() != 16 ||
        std::from_chars(shape->data(), shape->data() + shape->size(), h.shape, 16).ptr != shape->data() + 16)
      return refuse("its header lacks the passes, whether the last is done, or the hierarchy's shape");
    if (passes == 0 || passes > in.payload.size() / sizeof(std::uint64_t)) return refuse("a pass count out of range");
    h.lastPassDone = done == 1;
    h.iteration = int(iteration);
    h.seconds = seconds;
    PayloadReader payload(in.payload);
    const std::size_t size = in.payload.size();
    h.passes.resize(passes);
    bool ok = true;
    for (std::vector<DVec3>& b : h.passes) ok = ok && getVectors(payload, b, size) && finite(b);
    ok = ok && getVectors(payload, h.irradiance, size) && finite(h.irradiance);
    h.reports.resize(reports);
    ok = ok && getReports(payload, h.reports);
    if (!ok || !payload.atEnd()) return refuse("its payload does not match its header");
    return checkpoint;
  }

  std::uint64_t elements = 0, unshot = 0;
  if (!parseWhole(in.field("elements"), elements) || !parseWhole(in.field("unshot"), unshot) || unshot > 1)
    return refuse("its header lacks the elements or the unshot flag");
  // Every size is checked against the payload before anything is allocated.
  const std::uint64_t perElement = 3 * sizeof(double) * (1 + unshot);
  const std::uint64_t size = in.payload.size();
  if (elements > size / perElement || reports > size / perReport ||
      elements * perElement + reports * perReport != size)
    return refuse(fmt::format("{} elements and {} report rows do not fill its {} payload bytes", elements, reports,
                              size));
  SolveStart& state = checkpoint.state;
  state.iteration = int(iteration);
  state.seconds = seconds;
  state.radiosity.resize(elements);
  PayloadReader payload(in.payload);
  bool ok = payload.getArray(std::span(state.radiosity));
  if (unshot) {
    state.unshot.resize(elements);
    ok = ok && payload.getArray(std::span(state.unshot));
  }
  state.reports.resize(reports);
  ok = ok && getReports(payload, state.reports);
  if (!ok || !payload.atEnd()) return refuse("its payload does not match its header");
  if (!finite(state.radiosity) || !finite(state.unshot)) return refuse("a radiosity that is not finite");
  return checkpoint;
}

}  // namespace penumbra
