#include "radiosity/adaptive.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

namespace penumbra {
namespace {

double luminance(const DVec3& c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

std::uint64_t edgeKey(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | b;
}

/// Every undirected edge of the current elements, to the elements that have it whole.
std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> leafEdges(const RadiosityMesh& mesh) {
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> edges;
  for (std::uint32_t e = 0; e < mesh.size(); ++e) {
    const Element& el = mesh.elements[e];
    for (std::uint32_t k = 0; k < el.vertexCount; ++k)
      edges[edgeKey(el.vertices[k], el.vertices[(k + 1) % el.vertexCount])].push_back(e);
  }
  return edges;
}

/// The split machinery over one mesh: midpoints shared by edge, the 2:1 closure.
class Splitter {
 public:
  explicit Splitter(RadiosityMesh& mesh) : mesh_(mesh), edges_(leafEdges(mesh)), marked_(mesh.size(), false) {
    for (std::size_t i = 0; i < mesh.midpoints.size(); ++i) {
      const EdgeMidpoint& m = mesh.midpoints[i];
      midpointOf_.emplace(edgeKey(m.a, m.b), m.midpoint);
      parentOf_.emplace(m.midpoint, i);
    }
  }

  std::size_t markedCount() const { return markedCount_; }

  /// Marks `element` and what the 2:1 rule needs with it, unless that would
  /// take the marked count past `budget`; returns how many were marked.
  std::size_t markWithClosure(std::uint32_t element, std::size_t budget) {
    if (marked_[element]) return 0;
    std::vector<std::uint32_t> closure{element};
    std::unordered_set<std::uint32_t> inClosure{element};
    for (std::size_t next = 0; next < closure.size(); ++next) {
      const Element& el = mesh_.elements[closure[next]];
      for (std::uint32_t k = 0; k < el.vertexCount; ++k) {
        const std::uint32_t a = el.vertices[k], b = el.vertices[(k + 1) % el.vertexCount];
        for (const std::uint32_t coarse : coarserNeighbours(a, b))
          if (!marked_[coarse] && inClosure.insert(coarse).second) closure.push_back(coarse);
      }
    }
    if (markedCount_ + closure.size() > budget) return 0;
    for (std::uint32_t e : closure) marked_[e] = true;
    markedCount_ += closure.size();
    return closure.size();
  }

  /// Replaces every marked element by its four children, patch by patch.
  void split() {
    std::vector<Element> out;
    out.reserve(mesh_.size() + 3 * markedCount_);
    for (Patch& patch : mesh_.patches) {
      const std::uint32_t first = std::uint32_t(out.size());
      for (std::uint32_t e = patch.firstElement; e < patch.firstElement + patch.elementCount; ++e) {
        if (!marked_[e]) {
          out.push_back(mesh_.elements[e]);
          continue;
        }
        const Element parent = mesh_.elements[e];
        const auto& v = parent.vertices;
        if (parent.vertexCount == 4) {
          const std::uint32_t m01 = midpoint(v[0], v[1]), m12 = midpoint(v[1], v[2]), m23 = midpoint(v[2], v[3]),
                              m30 = midpoint(v[3], v[0]);
          const std::uint32_t c = push(0.25 * (vertex(v[0]) + vertex(v[1]) + vertex(v[2]) + vertex(v[3])));
          out.push_back(child(parent, {v[0], m01, c, m30}));
          out.push_back(child(parent, {m01, v[1], m12, c}));
          out.push_back(child(parent, {c, m12, v[2], m23}));
          out.push_back(child(parent, {m30, c, m23, v[3]}));
        } else {
          const std::uint32_t m01 = midpoint(v[0], v[1]), m12 = midpoint(v[1], v[2]), m20 = midpoint(v[2], v[0]);
          out.push_back(child(parent, {v[0], m01, m20}));
          out.push_back(child(parent, {m01, v[1], m12}));
          out.push_back(child(parent, {m20, m12, v[2]}));
          out.push_back(child(parent, {m01, m12, m20}));
        }
      }
      patch.firstElement = first;
      patch.elementCount = std::uint32_t(out.size()) - first;
    }
    mesh_.elements = std::move(out);
  }

 private:
  /// The unsplit elements whose whole edge contains (a, b) as one of its
  /// halves: splitting across (a, b) would put a second hanging vertex on them.
  std::vector<std::uint32_t> coarserNeighbours(std::uint32_t a, std::uint32_t b) const {
    std::vector<std::uint32_t> found;
    for (const auto& [hanging, other] : {std::pair{a, b}, std::pair{b, a}}) {
      const auto parent = parentOf_.find(hanging);
      if (parent == parentOf_.end()) continue;
      const EdgeMidpoint& m = mesh_.midpoints[parent->second];
      if (other != m.a && other != m.b) continue;  // (a, b) does not run along the parent edge
      const auto owners = edges_.find(edgeKey(m.a, m.b));
      if (owners != edges_.end()) found.insert(found.end(), owners->second.begin(), owners->second.end());
    }
    return found;
  }

  const DVec3& vertex(std::uint32_t id) const { return mesh_.vertices[id]; }

  std::uint32_t push(const DVec3& p) {
    mesh_.vertices.push_back(p);
    return std::uint32_t(mesh_.vertices.size() - 1);
  }

  std::uint32_t midpoint(std::uint32_t a, std::uint32_t b) {
    const auto [it, inserted] = midpointOf_.emplace(edgeKey(a, b), 0u);
    if (inserted) {
      it->second = push(0.5 * (vertex(a) + vertex(b)));
      mesh_.midpoints.push_back({std::min(a, b), std::max(a, b), it->second});
    }
    return it->second;
  }

  Element child(const Element& parent, std::initializer_list<std::uint32_t> ids) const {
    Element e = parent;
    e.vertexCount = std::uint32_t(ids.size());
    std::copy(ids.begin(), ids.end(), e.vertices.begin());
    // Fan triangles from corner 0: the area, and the area centroid.
    const DVec3& p0 = vertex(e.vertices[0]);
    DVec3 weighted(0.0);
    e.area = 0.0;
    for (std::uint32_t k = 1; k + 1 < e.vertexCount; ++k) {
      const DVec3& p1 = vertex(e.vertices[k]);
      const DVec3& p2 = vertex(e.vertices[k + 1]);
      const double a = 0.5 * glm::length(glm::cross(p1 - p0, p2 - p0));
      e.area += a;
      weighted += a * (p0 + p1 + p2) / 3.0;
    }
    e.centroid = e.area > 0.0 ? weighted / e.area : p0;
    return e;  // the parent's normal: children lie in its plane
  }

  RadiosityMesh& mesh_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> edges_;
  std::unordered_map<std::uint64_t, std::uint32_t> midpointOf_;
  std::unordered_map<std::uint32_t, std::size_t> parentOf_;  // midpoint vertex -> index in mesh.midpoints
  std::vector<bool> marked_;
  std::size_t markedCount_ = 0;
};

double since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::vector<double> neighbourContrast(const RadiosityMesh& mesh, std::span<const DVec3> radiosity) {
  std::vector<std::vector<std::uint32_t>> around(mesh.vertices.size());
  for (std::uint32_t e = 0; e < mesh.size(); ++e)
    for (std::uint32_t k = 0; k < mesh.elements[e].vertexCount; ++k) around[mesh.elements[e].vertices[k]].push_back(e);
  std::vector<double> contrast(mesh.size(), 0.0);
  for (std::uint32_t e = 0; e < mesh.size(); ++e) {
    const double y = luminance(radiosity[e]);
    for (std::uint32_t k = 0; k < mesh.elements[e].vertexCount; ++k)
      for (std::uint32_t other : around[mesh.elements[e].vertices[k]])
        contrast[e] = std::max(contrast[e], std::abs(y - luminance(radiosity[other])));
  }
  return contrast;
}

double meanReflectedLuminance(const RadiositySystem& system, std::span<const DVec3> radiosity) {
  double weighted = 0.0, area = 0.0;
  for (std::size_t i = 0; i < system.size(); ++i) {
    if (luminance(system.emission[i]) > 0.0) continue;
    weighted += system.area[i] * luminance(radiosity[i]);
    area += system.area[i];
  }
  return area > 0.0 ? weighted / area : 0.0;
}

RefineReport refineMesh(RadiosityMesh& mesh, std::span<const double> contrast, double limit, std::size_t maxElements) {
  std::vector<std::uint32_t> order;
  for (std::uint32_t e = 0; e < mesh.size(); ++e)
    if (contrast[e] > limit) order.push_back(e);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return contrast[a] > contrast[b]; });
  RefineReport report;
  report.candidates = order.size();
  if (order.empty() || mesh.size() >= maxElements) return report;
  Splitter splitter(mesh);
  const std::size_t budget = (maxElements - mesh.size()) / 3;  // each split adds three elements
  for (std::uint32_t e : order) {
    const std::size_t marked = splitter.markWithClosure(e, budget);
    if (marked > 1) report.forced += marked - 1;
  }
  report.split = splitter.markedCount();
  report.added = 3 * report.split;
  if (report.split > 0) splitter.split();
  return report;
}

RefineReport splitElements(RadiosityMesh& mesh, std::span<const std::uint32_t> elements) {
  std::vector<double> contrast(mesh.size(), 0.0);
  for (std::uint32_t e : elements) contrast[e] = 1.0;
  return refineMesh(mesh, contrast, 0.5, std::numeric_limits<std::size_t>::max() / 4);
}

void snapHangingVertices(const RadiosityMesh& mesh, std::vector<DVec3>& vertexValues) {
  if (mesh.midpoints.empty()) return;
  const auto edges = leafEdges(mesh);
  // The halves of an edge some element has whole, and their halves in turn:
  // without a 2:1 rule (hierarchical.h) a coarse edge carries several hanging
  // vertices, each on a segment of it whose ends are already snapped.
  std::unordered_set<std::uint64_t> alongWholeEdge;
  // Creation order is coarse to fine: a midpoint's ends are snapped before it.
  for (const EdgeMidpoint& m : mesh.midpoints) {
    const std::uint64_t key = edgeKey(m.a, m.b);
    if (!edges.contains(key) && !alongWholeEdge.contains(key)) continue;
    vertexValues[m.midpoint] = 0.5 * (vertexValues[m.a] + vertexValues[m.b]);
    alongWholeEdge.insert(edgeKey(m.a, m.midpoint));
    alongWholeEdge.insert(edgeKey(m.midpoint, m.b));
  }
}

Result<RadiosityResult> solveRadiosityAdaptive(const Scene& scene, const RadiosityOptions& options,
                                               Diagnostics& diagnostics) {
  const RadiositySettings& settings = options.settings;
  const auto start = std::chrono::steady_clock::now();
  RadiosityMesh mesh = meshForSolve(scene, options, diagnostics);
  RadiosityOptions passOptions = options;
  passOptions.mesh = &mesh;
  Result<RadiosityResult> solved = solveRadiosity(scene, passOptions, diagnostics);
  if (!solved) return solved;
  Stats adaptive;
  adaptive.set("adaptive.threshold", settings.adaptiveThreshold);
  adaptive.set("adaptive.initial_elements", std::int64_t(solved->mesh.size()));
  int passes = 0;
  const std::size_t maxElements = std::size_t(std::max(1, settings.maxElements));
  for (int pass = 1; pass <= settings.adaptivePasses; ++pass) {
    const RadiosityResult& current = solved.value();
    if (current.solution.cancelled) break;  // the interrupted pass's iterate is the answer
    const std::vector<double> contrast = neighbourContrast(current.mesh, current.solution.radiosity);
    const double limit = settings.adaptiveThreshold * meanReflectedLuminance(current.system, current.solution.radiosity);
    RadiosityMesh refined = current.mesh;
    const RefineReport report = refineMesh(refined, contrast, limit, maxElements);
    const std::string key = fmt::format("adaptive.pass{}", pass);
    adaptive.set(key + ".added", std::int64_t(report.added));
    adaptive.set(key + ".forced", std::int64_t(report.forced));
    adaptive.set(key + ".elements", std::int64_t(refined.size()));
    spdlog::info("adaptive pass {}: {} elements above the threshold, {} split ({} forced by the 2:1 rule), {} added, "
                 "{} elements",
                 pass, report.candidates, report.split, report.forced, report.added, refined.size());
    if (report.split == 0) {
      if (report.candidates > 0)
        diagnostics.warn("radiosity.adaptive-budget",
                         fmt::format("radiosity: adaptive subdivision stopped at {} elements (max_elements {}); {} "
                                     "elements still exceed the threshold",
                                     current.mesh.size(), maxElements, report.candidates));
      break;
    }
    ++passes;
    mesh = std::move(refined);
    passOptions.mesh = &mesh;
    Result<RadiosityResult> next = solveRadiosity(scene, passOptions, diagnostics);
    if (!next) return next;
    solved = std::move(next);
  }
  adaptive.set("adaptive.passes", std::int64_t(passes));
  adaptive.set("adaptive.seconds", since(start));
  solved->stats.merge(adaptive);
  return solved;
}

}  // namespace penumbra
