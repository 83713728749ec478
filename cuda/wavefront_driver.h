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
//   template <class T> T* data(Buffer<T>&);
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

  WavefrontDriver(Backend& backend, const SceneView& scene, std::uint32_t y0, std::uint32_t y1,
                  std::uint32_t maxPathsPerWave)
      : be_(backend), scene_(scene), y0_(y0), pixels_((y1 - y0) * scene.width),
        maxPaths_(std::max(maxPathsPerWave, 1u)) {}

  /// Every sample of every pixel of the rows; the film sums land in `out`.
  Status run(int adaptiveRounds, float adaptiveThreshold, WavefrontRows& out) {
    const std::uint32_t spp = scene_.samplesPerPixel;
    if (Status s = be_.copyIn(weightedSum_, std::vector<DVec3>(pixels_, DVec3(0.0))); !s) return s;
    if (Status s = be_.copyIn(weightSum_, std::vector<double>(pixels_, 0.0)); !s) return s;
    if (Status s = be_.copyIn(low_, std::vector<float>(pixels_, kInfinity)); !s) return s;
    if (Status s = be_.copyIn(high_, std::vector<float>(pixels_, 0.0f)); !s) return s;
    if (Status s = be_.copyIn(rejected_, std::vector<std::uint32_t>(pixels_, 0u)); !s) return s;
    if (Status s = runSamples(0, spp, false); !s) return s;
    if (adaptiveRounds > 1) {
      // raytrace/whitted.cpp: Mitchell's contrast of the first round decides.
      std::vector<float> lo, hi;
      if (Status s = be_.copyOut(low_, pixels_, lo); !s) return s;
      if (Status s = be_.copyOut(high_, pixels_, hi); !s) return s;
      std::vector<std::uint8_t> refine(pixels_, 0);
      std::uint64_t count = 0;
      for (std::uint32_t p = 0; p < pixels_; ++p) {
        refine[p] = hi[p] > 0.0f && (hi[p] - lo[p]) / (hi[p] + lo[p]) > adaptiveThreshold ? 1 : 0;
        count += refine[p];
      }
      out.figures.adaptivePixels += count;
      if (count > 0) {
        if (Status s = be_.copyIn(refine_, refine); !s) return s;
        if (Status s = runSamples(spp, spp * std::uint32_t(adaptiveRounds), true); !s) return s;
      }
    }
    std::vector<std::uint32_t> rejected;
    if (Status s = be_.copyOut(weightedSum_, pixels_, out.weightedSum); !s) return s;
    if (Status s = be_.copyOut(weightSum_, pixels_, out.weightSum); !s) return s;
    if (Status s = be_.copyOut(rejected_, pixels_, rejected); !s) return s;
    for (std::uint32_t r : rejected) figures_.rejectedSamples += r;
    figures_.stageMs = be_.stageMs;
    figures_.adaptivePixels = out.figures.adaptivePixels;
    out.figures = figures_;
    return {};
  }

 private:
  Status runSamples(std::uint32_t first, std::uint32_t last, bool refine) {
    const std::uint32_t perWave = std::max(1u, maxPaths_ / std::max(pixels_, 1u));
    for (std::uint32_t s = first; s < last; s += perWave) {
      const WaveShape wave{y0_, pixels_, s, std::min(perWave, last - s), refine ? be_.data(refine_) : nullptr};
      if (Status st = runWave(wave); !st) return st;
    }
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
    if (Status s = be_.launch("accumulate", wave.pixels,
                              AccumulateSamples{scene_, wave, be_.data(paths_), be_.data(nodeTable_),
                                                be_.data(resultTable_), int(levels), be_.data(weightedSum_),
                                                be_.data(weightSum_), be_.data(low_), be_.data(high_),
                                                be_.data(rejected_)});
        !s)
      return s;
    if (Status s = readCounters(); !s) return s;
    figures_.shadowRays += counterValues_[kShadowCrossings];
    figures_.cutByDepth += counterValues_[kCutByDepth];
    figures_.cutByWeight += counterValues_[kCutByWeight];
    return {};
  }

  Backend& be_;
  SceneView scene_;
  std::uint32_t y0_, pixels_, maxPaths_;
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
  Buffer<DVec3> weightedSum_;
  Buffer<double> weightSum_;
  Buffer<float> low_, high_;
  Buffer<std::uint32_t> rejected_;
  Buffer<std::uint8_t> refine_;
};

}  // namespace penumbra::cuda
