#include "radiosity/gpu_form_factors.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>
#include <thread>

#include "cuda/bvh_build.h"
#include "cuda/bvh_traverse.h"
#include "cuda/jacobi.h"
#include "cuda/traverse.h"
#include "radiosity/raycast_samples.h"
#include "radiosity/visibility_ray.h"

namespace penumbra {
namespace {

double since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// One row's sample pairs, pair after pair, and the rays that decide them.
struct RowSamples {
  std::vector<std::uint32_t> columns;  // j of each pair with samples
  std::vector<std::uint32_t> counts;   // its number of samples
  std::vector<double> unoccluded;      // its factor without occluders
  std::vector<RaycastSample> samples;
  std::vector<Ray> rays;               // one per sample that needs a ray
  std::vector<std::uint8_t> traced;    // per sample: 1 when it has a ray in `rays`
  std::size_t firstRay = 0;            // where `rays` starts in the batch
};

/// The traversal of a batch: on a device, or the same code on the host.
class BatchTracer {
 public:
  BatchTracer(const cuda::GpuBvh& bvh, std::unique_ptr<cuda::OcclusionTracer> device)
      : bvh_(bvh), device_(std::move(device)) {}

  Status occluded(const std::vector<Ray>& rays, std::vector<std::uint8_t>& out) {
    if (device_) return device_->traceAny(rays, out);
    const auto start = std::chrono::steady_clock::now();
    out.resize(rays.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 4096), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t k = r.begin(); k != r.end(); ++k) {
        cuda::GpuHit hit;
        out[k] = cuda::traverseBvh<true>(bvh_.nodes.data(), bvh_.triangles.data(), rays[k], hit) ? 1 : 0;
      }
    });
    hostSeconds_ += since(start);
    return {};
  }

  double seconds() const { return device_ ? device_->kernelSeconds() : hostSeconds_; }

 private:
  const cuda::GpuBvh& bvh_;
  std::unique_ptr<cuda::OcclusionTracer> device_;
  double hostSeconds_ = 0.0;
};

struct Worker {
  const RadiosityMesh& mesh;
  const RaycastSampler& sampler;
  double margin;
  std::size_t raysPerBatch;
  FormFactorMatrix& f;

  void sampleRow(std::size_t i, RowSamples& out) const {
    out = RowSamples{};
    const Element& ei = mesh.elements[i];
    RaycastSampler::Scratch scratch;
    std::vector<RaycastSample> pair;
    for (std::size_t j = 0; j < mesh.size(); ++j) {
      const double unoccluded = sampler.pairSamples(i, j, scratch, pair);
      if (unoccluded == 0.0) continue;
      out.columns.push_back(std::uint32_t(j));
      out.counts.push_back(std::uint32_t(pair.size()));
      out.unoccluded.push_back(unoccluded);
      const DVec3& nj = mesh.elements[j].normal;
      for (const RaycastSample& s : pair) {
        out.samples.push_back(s);
        const std::optional<Ray> ray = visibilityRay(s.from, ei.normal, s.to, nj, margin);
        out.traced.push_back(ray ? 1 : 0);
        if (ray) out.rays.push_back(*ray);
      }
    }
  }

  /// Rows [first, last) of F, in batches of about raysPerBatch rays.
  Status rows(std::size_t first, std::size_t last, BatchTracer& tracer, GpuFormFactorFigures& figures,
              std::uint64_t& raysCounted) const {
    const std::size_t perRow = std::max<std::size_t>(1, mesh.size() * std::size_t(sampler.samplesPerPair()));
    const std::size_t rowsPerBatch = std::max<std::size_t>(1, raysPerBatch / perRow);
    std::vector<RowSamples> batch;
    std::vector<Ray> rays;
    std::vector<std::uint8_t> occluded;
    for (std::size_t begin = first; begin < last; begin += rowsPerBatch) {
      const std::size_t end = std::min(last, begin + rowsPerBatch);
      auto start = std::chrono::steady_clock::now();
      batch.resize(end - begin);
      tbb::parallel_for(std::size_t(0), end - begin, [&](std::size_t r) { sampleRow(begin + r, batch[r]); });
      std::size_t total = 0;
      for (RowSamples& row : batch) {
        row.firstRay = total;
        total += row.rays.size();
        raysCounted += row.samples.size();
      }
      rays.resize(total);
      tbb::parallel_for(std::size_t(0), batch.size(), [&](std::size_t r) {
        std::copy(batch[r].rays.begin(), batch[r].rays.end(), rays.begin() + std::ptrdiff_t(batch[r].firstRay));
      });
      figures.sampleSeconds += since(start);
      if (Status s = tracer.occluded(rays, occluded); !s) return s;
      figures.rays += total;
      ++figures.batches;
      start = std::chrono::steady_clock::now();
      tbb::parallel_for(std::size_t(0), batch.size(), [&](std::size_t r) {
        const RowSamples& row = batch[r];
        const std::span<float> out = f.row(begin + r);
        std::vector<std::uint8_t> visible;
        std::size_t sample = 0, ray = row.firstRay;
        for (std::size_t p = 0; p < row.columns.size(); ++p) {
          visible.resize(row.counts[p]);
          for (std::uint32_t k = 0; k < row.counts[p]; ++k, ++sample)
            visible[k] = row.traced[sample] ? std::uint8_t(occluded[ray++] == 0) : std::uint8_t(1);
          out[row.columns[p]] = raycastFormFactor(
              row.unoccluded[p],
              std::span<const RaycastSample>(row.samples.data() + (sample - row.counts[p]), row.counts[p]), visible);
        }
      });
      figures.sampleSeconds += since(start);
    }
    return {};
  }
};

}  // namespace

Result<FormFactorMatrix> computeRaycastFormFactorsOnGpu(const Scene& scene, const RadiosityMesh& mesh,
                                                        const FormFactorOptions& options, const GpuOptions& gpu,
                                                        FormFactorCounters& counters, GpuFormFactorFigures* figures) {
  if (!scene.shapes.empty() || !scene.csgs.empty())
    return Error{"--device cuda traces the raycast form factors' visibility through the scene's triangles, and this "
                 "scene has analytic shapes or CSG objects (which block light on the CPU path); use --device cpu"};
  std::vector<int> devices;
  if (!gpu.traceOnHost) {
    Result<std::vector<int>> selected = cuda::selectDevices(gpu.gpus, gpu.forceVirtualGpus);
    if (!selected) return selected.error();
    devices = std::move(selected.value());
  }
  GpuFormFactorFigures local;
  GpuFormFactorFigures& fig = figures ? *figures : local;
  fig = GpuFormFactorFigures{};
  fig.devices = devices;

  auto start = std::chrono::steady_clock::now();
  const cuda::TriangleSoup soup = cuda::flattenScene(scene);
  Result<cuda::GpuBvh> bvh = cuda::buildGpuBvh(soup.vertices);
  if (!bvh) return bvh.error();
  fig.bvhBuildSeconds = since(start);
  fig.triangles = soup.size();

  const std::size_t n = mesh.size();
  FormFactorMatrix f(n);
  const RaycastSampler sampler(mesh, options.raycastSamples, options.seed);
  const Worker worker{mesh, sampler, visibilityMargin(scene), std::max<std::size_t>(1, gpu.raysPerBatch), f};

  if (devices.empty()) {
    BatchTracer tracer(bvh.value(), nullptr);
    std::uint64_t rays = 0;
    if (Status s = worker.rows(0, n, tracer, fig, rays); !s) return s.error();
    counters.rays += rays;
    fig.traceSeconds = tracer.seconds();
    return f;
  }

  // One host thread per GPU, each over the block of rows the Jacobi solve gives that GPU.
  const std::size_t count = devices.size();
  const std::size_t block = (n + count - 1) / count;
  std::vector<Status> status(count);
  std::vector<GpuFormFactorFigures> parts(count);
  std::vector<std::uint64_t> rays(count, 0);
  std::vector<double> seconds(count, 0.0);
  std::vector<std::thread> threads;
  for (std::size_t g = 0; g < count; ++g)
    threads.emplace_back([&, g] {
      Result<std::unique_ptr<cuda::OcclusionTracer>> device = cuda::OcclusionTracer::create(bvh.value(), devices[g]);
      if (!device) {
        status[g] = device.error();
        return;
      }
      BatchTracer tracer(bvh.value(), std::move(device.value()));
      status[g] = worker.rows(std::min(n, g * block), std::min(n, (g + 1) * block), tracer, parts[g], rays[g]);
      seconds[g] = tracer.seconds();
    });
  for (std::thread& t : threads) t.join();
  for (std::size_t g = 0; g < count; ++g) {
    if (!status[g]) return status[g].error();
    counters.rays += rays[g];
    fig.traceSeconds += seconds[g];
    fig.sampleSeconds += parts[g].sampleSeconds;
    fig.rays += parts[g].rays;
    fig.batches += parts[g].batches;
  }
  return f;
}

}  // namespace penumbra
