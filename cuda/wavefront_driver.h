#pragma once
// The wavefront renderer's schedule, written once over a Backend that owns
// memory and runs stages: the CUDA backend (cuda/wavefront.cu) launches one
// thread per work item, the host backend (cuda/wavefront_host.cpp) loops.
// Both run the stage functions of cuda/wavefront_stages.h, so the host
// backend tests exactly what the kernels compute.
//
// A Backend provides
//   template <class T> using Buffer = ...;                 // grow-only storage
//   template <class T> Status reserve(Buffer<T>&, std::size_t);
//   template <class T> T* data(Buffer<T>&);                // null before anything was stored
//   template <class T> Status copyIn(Buffer<T>&, const std::vector<T>&);
//   template <class T> Status copyOut(Buffer<T>&, std::size_t, std::vector<T>&);
//   template <class Stage> Status launch(const char* name, std::uint32_t count, const Stage&);
// and the stage times in `stageMs`.
#include <algorithm>
#include <array>
#include <vector>

#include "cuda/wavefront_run.h"
#include "cuda/wavefront_stages.h"

namespace penumbra::cuda {

template <class Backend>
class WavefrontDriver {
 public:
  template <class T>
  using Buffer = typename Backend::template Buffer<T>;

  WavefrontDriver(Backend& backend, const SceneView& scene, const WorkerSetup& setup)
      : be_(backend), scene_(scene), maxPaths_(std::max(setup.maxPathsPerWave, 1u)) {}

  /// WavefrontWorker::run: a wave covers whole samples of every pixel of the
  /// film's rows, as many as fit; `hooks.stop` is asked between waves.
  Status run(WavefrontFilm& film, const SampleSpan& span, const WaveHooks& hooks) {
    if (resident_ != &film) {
      if (Status s = store(); !s) return s;
      if (Status s = load(film); !s) return s;
    }
    std::uint64_t taken = pixels_;
    if (span.refine) {
      if (Status s = be_.copyIn(refine_, film.refine); !s) return s;
      taken = std::uint64_t(std::count(film.refine.begin(), film.refine.end(), std::uint8_t(1)));
    }
    const std::uint32_t perWave = std::max(1u, maxPaths_ / std::max(pixels_, 1u));
    for (std::uint32_t s = span.first; s < span.last; s += perWave) {
      if (hooks.stop && hooks.stop()) return {};
      const WaveShape wave{film.y0,
                           pixels_,
                           s,
                           std::min(perWave, span.last - s),
                           span.refine ? be_.data(refine_) : nullptr,
                           span.refine ? 0u : 1u};
      if (Status st = runWave(wave); !st) return st;
      const std::uint32_t end = wave.firstSample + wave.samples;
      if (span.refine) film.refineDone = end - span.first;
      else film.samplesDone = end;
      if (hooks.done) hooks.done(std::uint64_t(wave.samples) * taken);
    }
    return {};
  }

  /// WavefrontWorker::store.
  Status store() {
    if (!resident_) return {};
    WavefrontFilm& f = *resident_;
    resident_ = nullptr;
    const std::size_t n = f.pixels();
    const auto out = [&](auto& buffer, auto& host) { return host.empty() ? Status{} : be_.copyOut(buffer, n, host); };
    for (Status s : {out(weightedSum_, f.weightedSum), out(weightSum_, f.weightSum), out(low_, f.low),
                     out(high_, f.high), out(rejected_, f.rejected),
                     out(squaredWeightedSquares_, f.squaredWeightedSquares),
                     out(squaredWeightedSum_, f.squaredWeightedSum), out(squaredWeightSum_, f.squaredWeightSum),
                     out(firstHitWeight_, f.firstHitWeight), out(coverage_, f.coverage), out(albedo_, f.albedo),
                     out(normal_, f.normal), out(depth_, f.depth)})
      if (!s) return s;
    return {};
  }

  const WavefrontFigures& figures() {
    figures_.stageMs = be_.stageMs;
    return figures_;
  }

 private:
  Status load(WavefrontFilm& f) {
    pixels_ = std::uint32_t(f.pixels());
    const auto in = [&](auto& buffer, const auto& host) { return host.empty() ? Status{} : be_.copyIn(buffer, host); };
    for (Status s : {in(weightedSum_, f.weightedSum), in(weightSum_, f.weightSum), in(low_, f.low),
                     in(high_, f.high), in(rejected_, f.rejected),
                     in(squaredWeightedSquares_, f.squaredWeightedSquares),
                     in(squaredWeightedSum_, f.squaredWeightedSum), in(squaredWeightSum_, f.squaredWeightSum),
                     in(firstHitWeight_, f.firstHitWeight), in(coverage_, f.coverage), in(albedo_, f.albedo),
                     in(normal_, f.normal), in(depth_, f.depth)})
      if (!s) return s;
    moments_ = !f.squaredWeightSum.empty();
    firstHits_ = !f.firstHitWeight.empty();
    resident_ = &f;
    return {};
  }

  Status readCounters() {
    std::vector<std::uint32_t> c;
    if (Status s = be_.copyOut(counters_, kWaveCounterCount, c); !s) return s;
    std::copy(c.begin(), c.end(), counterValues_.begin());
    return {};
  }
  /// Zeroes one counter and keeps the others: they are read back first,
  /// because a stage may have counted since the last read (a transparent
  /// shadow's crossings were lost that way, once per shadow level).
  Status zeroCounter(WaveCounter which) {
    if (Status s = readCounters(); !s) return s;
    counterValues_[which] = 0;
    return be_.copyIn(counters_, std::vector<std::uint32_t>(counterValues_.begin(), counterValues_.end()));
  }

  template <class T>
  Status level(std::vector<Buffer<T>>& buffers, std::size_t d, std::size_t count) {
    if (buffers.size() <= d) buffers.resize(d + 1);
    return be_.reserve(buffers[d], std::max<std::size_t>(count, 1));
  }

  AccumulateSamples accumulateStage(const WaveShape& wave, int levels) {
    AccumulateSamples a{scene_, wave, be_.data(paths_), be_.data(nodeTable_), be_.data(resultTable_), levels,
                        be_.data(weightedSum_), be_.data(weightSum_), be_.data(low_), be_.data(high_),
                        be_.data(rejected_)};
    if (moments_) {
      a.squaredWeightedSquares = be_.data(squaredWeightedSquares_);
      a.squaredWeightedSum = be_.data(squaredWeightedSum_);
      a.squaredWeightSum = be_.data(squaredWeightSum_);
    }
    if (firstHits_ && wave.firstHits) {
      a.firstHitWeight = be_.data(firstHitWeight_);
      a.coverage = be_.data(coverage_);
      a.albedo = be_.data(albedo_);
      a.normal = be_.data(normal_);
      a.depth = be_.data(depth_);
    }
    return a;
  }

  Status runWave(const WaveShape& wave) {
    ++figures_.waves;
    const std::uint32_t paths = wave.samples * wave.pixels;
    counterValues_.fill(0);
    if (Status s = be_.copyIn(counters_, std::vector<std::uint32_t>(kWaveCounterCount, 0u)); !s) return s;
    if (Status s = be_.reserve(paths_, paths); !s) return s;
    if (Status s = level(queues_, 0, paths); !s) return s;
    std::uint32_t* counters = be_.data(counters_);
    if (Status s = be_.launch("generate", paths,
                              GenerateCameraRays{scene_, wave, be_.data(paths_), be_.data(queues_[0]), counters});
        !s)
      return s;
    if (Status s = readCounters(); !s) return s;

    // Trace and shade level by level; each level's shading fills the next queue.
    std::vector<std::uint32_t> counts{counterValues_[kNextQueue]};
    for (std::size_t d = 0; counts[d] > 0; ++d) {
      const std::uint32_t n = counts[d];
      if (Status s = level(hits_, d, n); !s) return s;
      if (Status s = level(nodes_, d, n); !s) return s;
      if (Status s = be_.launch(d == 0 ? "trace_primary" : "trace_secondary", n,
                                TraceClosest{scene_, be_.data(queues_[d]), be_.data(hits_[d])});
          !s)
        return s;
      const bool children = scene_.integrator == WfIntegrator::Whitted && int(d) < scene_.maxDepth;
      if (children) {
        if (Status s = level(queues_, d + 1, std::size_t(2) * n); !s) return s;
        if (Status s = zeroCounter(kNextQueue); !s) return s;
      }
      if (Status s = be_.launch("shade", n,
                                ShadeNodes{scene_, be_.data(queues_[d]), be_.data(hits_[d]), be_.data(nodes_[d]),
                                           int(d), children ? be_.data(queues_[d + 1]) : nullptr, counters});
          !s)
        return s;
      if (Status s = readCounters(); !s) return s;
      counts.push_back(children ? counterValues_[kNextQueue] : 0u);
    }
    const std::size_t levels = counts.size() - 1;
    figures_.primaryRays += counts[0];
    for (std::size_t d = 1; d < levels; ++d) figures_.secondaryRays += counts[d];

    // Depth-first ranks of the nodes that draw area-light numbers.
    if (scene_.drawsPerShadedPoint() > 0 && levels > 1) {
      for (std::size_t d = levels; d-- > 0;) {
        NodeRecord* next = d + 1 < levels ? be_.data(nodes_[d + 1]) : nullptr;
        if (Status s = be_.launch("rank", counts[d], CountShadedSubtrees{be_.data(nodes_[d]), next}); !s) return s;
      }
      for (std::size_t d = 0; d + 1 < levels; ++d)
        if (Status s = be_.launch("rank", counts[d], RankChildren{be_.data(nodes_[d]), be_.data(nodes_[d + 1])}); !s)
          return s;
    }

    // Shadow rays, a level at a time: emit into one queue, trace it.
    const std::uint32_t slots = scene_.shadowSlots();
    std::vector<NodeRecord*> nodeTable(levels, nullptr);
    std::vector<Rgb*> resultTable(levels, nullptr);
    for (std::size_t d = 0; d < levels; ++d) {
      nodeTable[d] = be_.data(nodes_[d]);
      if (slots == 0) continue;
      const std::size_t n = std::size_t(counts[d]) * slots;
      if (Status s = level(results_, d, n); !s) return s;
      if (Status s = be_.reserve(shadows_, n); !s) return s;
      resultTable[d] = be_.data(results_[d]);
      if (Status s = zeroCounter(kShadowQueue); !s) return s;
      if (Status s = be_.launch("shadow_emit", counts[d],
                                EmitShadowRays{scene_, be_.data(nodes_[d]), be_.data(paths_), resultTable[d],
                                               be_.data(shadows_), counters});
          !s)
        return s;
      if (Status s = readCounters(); !s) return s;
      const std::uint32_t shadowCount = counterValues_[kShadowQueue];
      figures_.shadowRays += shadowCount;
      if (Status s = be_.launch("trace_shadow", shadowCount,
                                TraceShadowRays{scene_, be_.data(shadows_), resultTable[d], counters});
          !s)
        return s;
    }

    if (Status s = be_.copyIn(nodeTable_, nodeTable); !s) return s;
    if (Status s = be_.copyIn(resultTable_, resultTable); !s) return s;
    if (Status s = be_.launch("accumulate", wave.pixels, accumulateStage(wave, int(levels))); !s) return s;
    if (Status s = readCounters(); !s) return s;
    figures_.shadowRays += counterValues_[kShadowCrossings];
    figures_.cutByDepth += counterValues_[kCutByDepth];
    figures_.cutByWeight += counterValues_[kCutByWeight];
    return {};
  }

  Backend& be_;
  SceneView scene_;
  std::uint32_t maxPaths_;
  std::uint32_t pixels_ = 0;             // of the resident film
  WavefrontFilm* resident_ = nullptr;    // whose sums the buffers below hold
  bool moments_ = false, firstHits_ = false;
  WavefrontFigures figures_;
  std::array<std::uint32_t, kWaveCounterCount> counterValues_{};

  Buffer<std::uint32_t> counters_;
  Buffer<PathState> paths_;
  std::vector<Buffer<RayItem>> queues_;
  std::vector<Buffer<WfHit>> hits_;
  std::vector<Buffer<NodeRecord>> nodes_;
  std::vector<Buffer<Rgb>> results_;
  Buffer<ShadowItem> shadows_;
  Buffer<NodeRecord*> nodeTable_;
  Buffer<Rgb*> resultTable_;
  // The resident film's sums.
  Buffer<DVec3> weightedSum_;
  Buffer<double> weightSum_;
  Buffer<float> low_, high_;
  Buffer<std::uint32_t> rejected_;
  Buffer<DVec3> squaredWeightedSquares_, squaredWeightedSum_;
  Buffer<double> squaredWeightSum_;
  Buffer<double> firstHitWeight_, coverage_;
  Buffer<DVec3> albedo_, normal_;
  Buffer<float> depth_;
  Buffer<std::uint8_t> refine_;
};

}  // namespace penumbra::cuda
