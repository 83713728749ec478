#include "radiosity/hierarchical.h"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "radiosity/element_geometry.h"
#include "radiosity/solver_common.h"

namespace penumbra {
namespace {

struct Link {
  std::uint32_t receiver;
  std::uint32_t source;
  float k;
};

double maxChannel(const DVec3& c) { return std::max(c.x, std::max(c.y, c.z)); }

std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

double uniform(std::uint64_t& state) {
  state = mix(state);
  return double(state >> 11) * 0x1.0p-53;
}

double since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// How far normaliseRows may raise a leaf's cluster links towards its
/// closed fraction: a leaf whose links fall far short has its transport
/// missing elsewhere (links whose rays were all blocked), which more
/// through its cluster links would misplace.
constexpr double kLargestRaise = 2.0;

class Solver {
 public:
  Solver(const RadiosityMesh& roots, const RadiositySystem& system, const HierarchicalOptions& options)
      : roots_(roots),
        tree_(roots, system, options.floor),
        options_(options),
        clock_(options.start ? options.start->seconds : 0.0) {
    double emitted = 0.0, area = 0.0;
    for (std::size_t i = 0; i < system.size(); ++i) {
      emitted += system.area[i] * maxChannel(system.emission[i]);
      area += system.area[i];
    }
    threshold_ = options.epsilon * (area > 0.0 ? emitted / area : 0.0);
    // The size below which a node need not be split: the floor's area, or a
    // square of its edge; quadtree children of a node just above it are
    // down to a quarter of it.
    const ElementFloor& f = options.floor;
    floorArea_ = 0.25 * (f.area > 0.0 ? f.area : f.edge * f.edge);
    // Without a floor, a thousandth of the scene.
    minClusterRadius_ = floorArea_ > 0.0 ? std::sqrt(floorArea_)
                        : tree_.root() != kNoNode ? 1e-3 * tree_[tree_.root()].radius : 0.0;
    b_.assign(tree_.size(), DVec3(0.0));
    for (std::uint32_t i = 0; i < roots.size(); ++i) b_[i] = tree_[i].emission;
    pull(tree_.root());
  }

  Result<HierarchicalSolution> run();

 private:
  /// True when nothing of j lies in front of i's plane or nothing of i in front of j's.
  bool facingAway(std::uint32_t i, std::uint32_t j) const {
    return behind(i, j) || behind(j, i);
  }
  bool behind(std::uint32_t plane, std::uint32_t other) const {
    const HierarchyNode& p = tree_[plane];
    if (p.cluster()) return false;
    const HierarchyNode& o = tree_[other];
    const double slack = 1e-9 * (p.radius + o.radius);
    for (int k = 0; k < 8; ++k) {
      const DVec3 corner((k & 1) ? o.hi.x : o.lo.x, (k & 2) ? o.hi.y : o.lo.y, (k & 4) ? o.hi.z : o.lo.z);
      if (glm::dot(p.normal, corner - p.centroid) > slack) return false;
    }
    return true;
  }

  /// An upper bound on the unoccluded form factor from i to j (the header says how).
  double formFactorBound(std::uint32_t i, std::uint32_t j) const {
    const HierarchyNode& a = tree_[i];
    const HierarchyNode& s = tree_[j];
    const DVec3 d = s.centroid - a.centroid;
    const double r = glm::length(d);
    const double gap = r - a.radius - s.radius;
    // Reciprocity, A_i F_ij = A_j F_ji <= A_j: a small source cannot fill a
    // large receiver's view, however close.
    const double reciprocal = a.area > 0.0 ? s.area / a.area : 1.0;
    if (gap <= 0.0 || r <= 0.0) return std::min(1.0, reciprocal);
    const DVec3 dir = d / r;
    const double spread = std::min(1.0, (a.radius + s.radius) / r);
    const double cosI = a.cluster() ? 1.0 : std::clamp(glm::dot(a.normal, dir) + spread, 0.0, 1.0);
    const double g = std::min(s.area, tree_.projectedArea(j, -dir) + spread * s.area);
    return std::min({1.0, reciprocal, g * cosI / (std::numbers::pi * gap * gap)});
  }

  /// Whether refinement may open or split node i for a link to another node:
  /// a cluster no larger than the element floor stands for its members (its
  /// self-link still opens, so its members' exchange among themselves is
  /// kept); otherwise a dense model's clusters, whose bounding spheres
  /// overlap, would be refined against each other down to its triangles.
  /// Nor is a node with no more area than a quarter of a floor element
  /// (floorArea_): a cluster of slivers has a bounding sphere of their
  /// length however few it holds, and was refined down to sliver pairs,
  /// n^2 links among a CAD model's tessellated cylinders; a sliver element
  /// longer than the floor's edge is not split for its length alone.
  bool refinable(std::uint32_t i) const {
    const HierarchyNode& n = tree_[i];
    if (floorArea_ > 0.0 && n.area <= floorArea_) return false;
    if (n.cluster()) return n.radius > minClusterRadius_;
    return tree_.splittable(i);
  }

  double oracle(std::uint32_t i, std::uint32_t j) const {
    // A receiver smaller than the floor counts by its share of a floor-sized
    // element: detail the floor says not to resolve is not refined for. Without
    // it the many tiny triangles of a model would link to every neighbour.
    const double a = tree_[i].area;
    const double share = floorArea_ > 0.0 && a < floorArea_ ? a / floorArea_ : 1.0;
    return maxChannel(tree_[i].reflectance) * maxChannel(b_[j]) * formFactorBound(i, j) * share;
  }

  /// Links for the transfer i <- j, refined while the oracle asks and the nodes allow.
  void refine(std::uint32_t i, std::uint32_t j) {
    if (i == j) {
      const HierarchyNode& n = tree_[i];
      if (!n.cluster()) return;  // a planar element sees nothing of itself
      const auto children = n.children;
      for (std::uint32_t a = 0; a < 2; ++a)
        for (std::uint32_t c = 0; c < 2; ++c) refine(children[a], children[c]);
      return;
    }
    if (facingAway(i, j)) return;
    const bool wanted = oracle(i, j) > threshold_;
    if (wanted && links_.size() >= options_.maxLinks) capped_ = true;
    if (wanted && !capped_) {
      const bool si = refinable(i), sj = refinable(j);
      if (si || sj) {
        const bool splitReceiver = si && (!sj || tree_[i].radius >= tree_[j].radius);
        const std::uint32_t node = splitReceiver ? i : j;
        if (tree_[node].leaf()) {
          tree_.split(node);
          const DVec3 inherited = b_[node];
          b_.resize(tree_.size(), inherited);
        }
        const HierarchyNode& n = tree_[node];
        const auto children = n.children;
        const std::uint32_t count = n.childCount;
        for (std::uint32_t c = 0; c < count; ++c) {
          if (splitReceiver)
            refine(children[c], j);
          else
            refine(i, children[c]);
        }
        return;
      }
    }
    links_.push_back({i, j, -1.0f});
  }

  /// K of every link not yet computed, in parallel.
  void computeLinks(std::size_t from);
  float linkFactor(const Link& link, std::uint64_t& rays) const;

  void pull(std::uint32_t i) {
    const HierarchyNode& n = tree_[i];
    if (n.leaf()) return;
    DVec3 sum(0.0);
    for (std::uint32_t c = 0; c < n.childCount; ++c) {
      pull(n.children[c]);
      sum += tree_[n.children[c]].area * b_[n.children[c]];
    }
    b_[i] = n.area > 0.0 ? sum / n.area : DVec3(0.0);
  }

  /// Pushes irradiance to the leaves, sets B there and pulls it up; returns
  /// the node's new B. Adds the leaves' A |dB|^2 and A |B|^2.
  DVec3 pushPull(std::uint32_t i, const DVec3& above, double& change, double& size) {
    const HierarchyNode& n = tree_[i];
    const DVec3 h = above + gathered_[i];
    if (n.leaf()) {
      // A leaf with no open part has nothing to reflect from (open_area.h).
      const DVec3 b = divisor_[i] > 0.0 ? n.emission + n.reflectance * h : n.emission;
      const DVec3 d = b - b_[i];
      change += n.area * glm::dot(d, d);
      size += n.area * glm::dot(b, b);
      b_[i] = b;
      total_[i] = h;
      return b;
    }
    DVec3 sum(0.0);
    for (std::uint32_t c = 0; c < n.childCount; ++c)
      sum += tree_[n.children[c]].area * pushPull(n.children[c], h, change, size);
    b_[i] = n.area > 0.0 ? sum / n.area : DVec3(0.0);
    return b_[i];
  }

  /// Adds each leaf's irradiance from gathered_ (its own and its ancestors') into `out`.
  void pushIrradiance(std::uint32_t i, const DVec3& above, std::vector<DVec3>& out) const {
    const HierarchyNode& n = tree_[i];
    const DVec3 h = above + gathered_[i];
    if (n.leaf()) {
      out[i] = h;
      return;
    }
    for (std::uint32_t c = 0; c < n.childCount; ++c) pushIrradiance(n.children[c], h, out);
  }

  /// Per node (leaves set), the irradiance that the links carry straight from
  /// emitters: the gather with every element sending its E alone. The
  /// hybrid traces that part itself (render_integrators.h); total_ less it is
  /// the light that has bounced at least once.
  std::vector<DVec3> directIrradiance() {
    if (offsets_.size() != tree_.size() + 1) return std::vector<DVec3>(tree_.size(), DVec3(0.0));  // no links
    const std::vector<DVec3> b = b_, out = out_;
    for (std::uint32_t i = 0; i < tree_.size(); ++i)
      if (!tree_[i].cluster()) b_[i] = tree_[i].emission;
    pull(tree_.root());
    pullSent(tree_.root());
    gather();
    std::vector<DVec3> direct(tree_.size(), DVec3(0.0));
    pushIrradiance(tree_.root(), DVec3(0.0), direct);
    b_ = b;
    out_ = out;
    return direct;
  }

  void sortLinks() {
    std::sort(links_.begin(), links_.end(), [](const Link& a, const Link& b) {
      return a.receiver != b.receiver ? a.receiver < b.receiver : a.source < b.source;
    });
    offsets_.assign(tree_.size() + 1, 0);
    for (const Link& l : links_) ++offsets_[l.receiver + 1];
    for (std::size_t i = 0; i < tree_.size(); ++i) offsets_[i + 1] += offsets_[i];
  }

  void gather() {
    gathered_.assign(tree_.size(), DVec3(0.0));
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tree_.size(), 256), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        DVec3 sum(0.0);
        const bool receiverCluster = tree_[std::uint32_t(i)].cluster();
        for (std::size_t l = offsets_[i]; l < offsets_[i + 1]; ++l) {
          const std::uint32_t j = links_[l].source;
          sum += double(links_[l].k) * (receiverCluster || tree_[j].cluster() ? out_[j] : sent(j));
        }
        gathered_[i] = sum;
      }
    });
  }

  bool clusterLink(const Link& l) const { return tree_[l.receiver].cluster() || tree_[l.source].cluster(); }

  /// A leaf's power leaves through the links of its own node and of every
  /// ancestor (a link from a cluster carries each member's share by area),
  /// so its row sum is the sum over that path of S_a = sum_i A_i K_ia / A_a,
  /// which a closed scene makes 1. Element-to-element factors are close to
  /// exact; cluster links are centroid estimates over projected areas
  /// estimated from above, which overstate it. So where a leaf's row sum
  /// is over 1, what it sends into cluster links is scaled (sendScale_) to
  /// bring it to 1: no leaf sends out more than it has. Given the closed
  /// fractions (what each row should sum to), a leaf's cluster links are
  /// scaled to bring its row to that, up as well as down (at most
  /// kLargestRaise times): bringing rows down only left those the centroid
  /// estimates and the 16 rays had made short, 1.1-1.4 % of the power in a
  /// closed room with a finely tessellated sphere.
  void normaliseRows() {
    std::vector<double> elementRows(tree_.size(), 0.0), clusterRows(tree_.size(), 0.0);
    for (const Link& l : links_) {
      // What the source's open part sends through the link, over its power.
      const double a = tree_[l.source].area * divisor_[l.source];
      if (a > 0.0) (clusterLink(l) ? clusterRows : elementRows)[l.source] += tree_[l.receiver].area * double(l.k) / a;
    }
    sendScale_.assign(tree_.size(), 1.0);
    largestRowSum_ = 0.0;
    normalise(tree_.root(), 0.0, 0.0, elementRows, clusterRows);
  }
  void normalise(std::uint32_t i, double elements, double clusters, const std::vector<double>& elementRows,
                 const std::vector<double>& clusterRows) {
    const HierarchyNode& n = tree_[i];
    elements += elementRows[i];
    clusters += clusterRows[i];
    for (std::uint32_t c = 0; c < n.childCount; ++c) normalise(n.children[c], elements, clusters, elementRows, clusterRows);
    if (!n.leaf()) return;
    const double sum = elements + clusters;
    largestRowSum_ = std::max(largestRowSum_, sum);
    if (clusters <= 0.0) return;
    if (options_.closedFractions)
      sendScale_[i] = std::clamp((closed_[i] - elements) / clusters, 0.0, kLargestRaise);
    else if (sum > 1.0)
      sendScale_[i] = std::max(0.0, 1.0 - elements) / clusters;
  }

  /// out_: what each node sends into cluster links, sent() with its leaves'
  /// sendScale_ applied (the ratio of their scaled to unscaled area-weighted
  /// sums). Returns those two sums for node i.
  std::pair<DVec3, DVec3> pullSent(std::uint32_t i) {
    const HierarchyNode& n = tree_[i];
    const DVec3 raw = sent(i);
    if (n.leaf()) {
      out_[i] = sendScale_[i] * raw;
      return {n.area * raw, n.area * out_[i]};
    }
    DVec3 rawSum(0.0), scaledSum(0.0);
    for (std::uint32_t c = 0; c < n.childCount; ++c) {
      const auto [r, sc] = pullSent(n.children[c]);
      rawSum += r;
      scaledSum += sc;
    }
    for (int k = 0; k < 3; ++k) out_[i][k] = rawSum[k] > 0.0 ? raw[k] * scaledSum[k] / rawSum[k] : raw[k];
    return {n.area * raw, n.area * out_[i]};
  }

  /// What node j sends per area of its open part: its rays from buried points
  /// are blocked already, so the whole-area mean B would count burial twice.
  /// B - E is the reflected light over the node's whole area, so per open
  /// area it is (B - E) / d with d the node's divisor (setDivisors).
  DVec3 sent(std::uint32_t j) const {
    const double d = divisor_[j];
    if (d >= 1.0) return b_[j];
    const DVec3& e = emission_[j];
    return d > 0.0 ? e + (b_[j] - e) / d : e;
  }

  /// divisor_ of every node, from the open fractions and the links' factors
  /// (view_). A leaf's open fraction f is an estimate from 64 strata, and its
  /// links' K see its burial through 16 rays each: for an element almost
  /// wholly buried the two disagree (a sliver triangle with one corner out
  /// of a solid gets f = 1e-4 while some of its links' rays pass), and a
  /// gathered irradiance from links that see more of its hemisphere than f
  /// says, divided by f, sent more than it received; over links between
  /// such slivers the iteration diverged. So, as the dense path divides a row
  /// (restrictRowToOpenArea), the divisor is d = min(1, max(f, R)), R the
  /// sum of the K that the leaf gathers through (its links and its
  /// ancestors'), 0 where f = 0. Then, by the factors as computed, no leaf
  /// sends more than rho times the largest B of its sources (normaliseRows
  /// may raise cluster links towards the closed fractions, but no row over
  /// 1, which bounds the iteration by power); an inner node's divisor is its
  /// leaves' area mean, so it sends its open part's mean.
  double setDivisors(std::uint32_t i, double above) {
    const HierarchyNode& n = tree_[i];
    const double r = above + view_[i];
    if (n.leaf()) {
      const double f = n.cluster() ? 1.0 : open_[i];
      divisor_[i] = f >= 1.0 ? 1.0 : f <= 0.0 ? 0.0 : std::min(1.0, std::max(f, r));
      return n.area * divisor_[i];
    }
    double sum = 0.0;
    for (std::uint32_t c = 0; c < n.childCount; ++c) sum += setDivisors(n.children[c], r);
    divisor_[i] = n.area > 0.0 ? std::min(1.0, sum / n.area) : 1.0;
    return sum;
  }

  /// view_ (the sum of K over each node's own links as receiver) and divisor_.
  void setViews() {
    view_.assign(tree_.size(), 0.0);
    for (const Link& l : links_) view_[l.receiver] += double(l.k);
    divisor_.assign(tree_.size(), 1.0);
    setDivisors(tree_.root(), 0.0);
    emission_.resize(tree_.size(), DVec3(0.0));
    for (std::uint32_t i = 0; i < tree_.size(); ++i)
      if (!tree_[i].cluster()) emission_[i] = tree_[i].emission;
    pullEmission(tree_.root());
  }
  void pullEmission(std::uint32_t i) {
    const HierarchyNode& n = tree_[i];
    if (!n.cluster()) return;  // an element's children emit what it does
    DVec3 sum(0.0);
    for (std::uint32_t c = 0; c < n.childCount; ++c) {
      pullEmission(n.children[c]);
      sum += tree_[n.children[c]].area * emission_[n.children[c]];
    }
    emission_[i] = n.area > 0.0 ? sum / n.area : DVec3(0.0);
  }

  /// The open fractions of the element nodes made since the last call.
  void computeOpenFractions() {
    const std::size_t from = open_.size();
    open_.resize(tree_.size(), 1.0);
    closed_.resize(tree_.size(), 1.0);
    if ((!options_.openFractions && !options_.closedFractions) || from == tree_.size()) return;
    RadiosityMesh mesh;
    mesh.vertices.assign(tree_.vertices().begin(), tree_.vertices().end());
    std::vector<std::uint32_t> nodes;
    for (std::uint32_t i = std::uint32_t(from); i < tree_.size(); ++i) {
      const HierarchyNode& n = tree_[i];
      if (n.cluster()) continue;
      mesh.elements.push_back(n.asElement());
      nodes.push_back(i);
    }
    if (options_.openFractions) {
      const std::vector<double> f = options_.openFractions(mesh);
      for (std::size_t k = 0; k < nodes.size(); ++k) open_[nodes[k]] = f[k];
    }
    if (options_.closedFractions) {
      const std::vector<double> c = options_.closedFractions(mesh);
      for (std::size_t k = 0; k < nodes.size(); ++k) closed_[nodes[k]] = c[k];
    }
  }

  /// Jacobi iterations over the current links until the tolerance; false when
  /// the iteration limit or a cancellation stopped it.
  bool iterate(Solution& solution, int pass);

  void status(const std::string& text) const {
    if (options_.onStatus) options_.onStatus(text);
  }

  /// Passes this iteration's state to HierarchicalOptions::onState.
  void keepState(const Solution& solution, bool passDone) {
    if (!options_.onState) return;
    state_.passes.back() = b_;
    state_.lastPassDone = passDone;
    state_.shape = shape_;
    state_.irradiance = total_;
    state_.iteration = iteration_;
    state_.seconds = solution.reports.back().seconds;
    state_.reports.push_back(solution.reports.back());
    options_.onState(state_);
  }

  /// Continuing a stopped solve (HierarchicalOptions::start): pass `pass`'s
  /// links are rebuilt; it takes the B its iterations ended with. True when
  /// the pass needs no more iterations; an Error where the rebuilt hierarchy
  /// is not the one the state was taken on.
  Result<bool> replay(int pass, Solution& solution);

  const RadiosityMesh& roots_;
  Hierarchy tree_;
  const HierarchicalOptions& options_;
  double threshold_ = 0.0;
  double floorArea_ = 0.0;
  double minClusterRadius_ = 0.0;
  bool capped_ = false;
  std::string diverged_;  // why the iteration stopped with a non-finite B  // refinement stopped at HierarchicalOptions::maxLinks
  std::vector<DVec3> b_, gathered_, total_;
  std::vector<double> sendScale_;  // per node (normaliseRows)
  std::vector<DVec3> out_;         // per node (pullSent)
  double largestRowSum_ = 0.0;
  std::vector<double> open_;  // per node: the open fraction of an element, 1 for clusters
  std::vector<double> closed_;  // per node: HierarchicalOptions::closedFractions of an element, 1 for clusters
  std::vector<double> view_;     // per node: the sum of K over the links it receives through
  std::vector<double> divisor_;  // per node (setDivisors)
  std::vector<DVec3> emission_;  // per node: E, for a cluster its members' area mean
  std::vector<Link> links_;
  std::vector<std::size_t> offsets_;
  std::atomic<std::uint64_t> rays_{0};
  int iteration_ = 0;
  std::uint64_t shape_ = 0;  // HierarchicalState::shape
  HierarchicalState state_;  // with HierarchicalOptions::onState
  detail::SolveClock clock_;
};

Result<bool> Solver::replay(int pass, Solution& solution) {
  const HierarchicalState& from = *options_.start;
  const std::vector<DVec3>& b = from.passes[std::size_t(pass - 1)];
  const bool last = std::size_t(pass) == from.passes.size();
  if (b.size() != tree_.size() || (last && (shape_ != from.shape || from.irradiance.size() != tree_.size())))
    return Error{fmt::format("the hierarchy rebuilt for pass {} ({} nodes, {} links) is not the one the solve to "
                             "continue had; solve again without --resume",
                             pass, tree_.size(), links_.size())};
  b_ = b;
  pullSent(tree_.root());
  if (options_.onState) state_.passes.back() = b_;
  if (!last) return true;
  total_ = from.irradiance;
  iteration_ = from.iteration;
  solution.reports = from.reports;
  solution.iterations = iteration_;
  solution.residual = from.reports.empty() ? 0.0 : from.reports.back().residual;
  if (options_.onState) {
    state_.reports = from.reports;
    state_.irradiance = total_;
    state_.iteration = iteration_;
    state_.lastPassDone = from.lastPassDone;
    state_.shape = shape_;
  }
  return from.lastPassDone;
}

float Solver::linkFactor(const Link& link, std::uint64_t& rays) const {
  const std::uint32_t i = link.receiver, j = link.source;
  const HierarchyNode& a = tree_[i];
  const HierarchyNode& s = tree_[j];
  double k = 0.0;
  if (!a.cluster() && !s.cluster()) {
    const std::vector<DVec3> receiver = tree_.polygon(i);
    const std::vector<DVec3> source = tree_.polygon(j);
    const double r = glm::length(s.centroid - a.centroid);
    // The kernel varies fastest where the pair is close: more points there.
    const int order = r < 2.0 * (a.radius + s.radius) ? 5 : 2;
    for (const QuadraturePoint& q : polygonQuadrature(receiver, order))
      k += q.weight * pointToPolygonFormFactor(q.p, a.normal, source, s.normal);
  } else {
    const DVec3 d = s.centroid - a.centroid;
    const double r2 = glm::dot(d, d);
    if (r2 <= 0.0) return 0.0f;
    const DVec3 dir = d / std::sqrt(r2);
    const double g = tree_.projectedArea(j, -dir);
    const double c = a.cluster() ? (a.area > 0.0 ? tree_.projectedArea(i, dir) / a.area : 0.0)
                                 : std::max(0.0, glm::dot(a.normal, dir));
    k = g * c / (std::numbers::pi * r2 + g);
  }
  // Two elements with no unoccluded transfer between them: marked for
  // dropping. A cluster's K is a centroid estimate (zero when its centroid
  // direction misses its projected areas) while its members may exchange
  // light, so its links stay for re-refinement to split.
  if (k <= 0.0) return a.cluster() || s.cluster() ? 0.0f : -1.0f;
  const int n = options_.visibility ? options_.visibilityRays : 0;
  if (n > 0) {
    std::uint64_t state = mix(options_.seed ^ (std::uint64_t(i) << 32 | j));
    int seen = 0;
    const int side = std::max(1, int(std::lround(std::sqrt(double(n)))));
    for (int ray = 0; ray < n; ++ray) {
      // Strata on the receiver, in reversed order on the source, jittered.
      const int sr = ray % (side * side), ss = side * side - 1 - sr;
      const double u0 = (sr % side + uniform(state)) / side, v0 = (sr / side + uniform(state)) / side;
      const double u1 = (ss % side + uniform(state)) / side, v1 = (ss / side + uniform(state)) / side;
      DVec3 na, ns;
      const DVec3 pa = tree_.samplePoint(i, u0, v0, uniform(state), na);
      const DVec3 ps = tree_.samplePoint(j, u1, v1, uniform(state), ns);
      // Lift each end to the side that faces the other, as the ray's margin expects.
      const DVec3 towards = ps - pa;
      const DVec3 fa = glm::dot(na, towards) >= 0.0 ? na : -na;
      const DVec3 fs = glm::dot(ns, towards) <= 0.0 ? ns : -ns;
      if (options_.visibility->visible(pa, fa, ps, fs)) ++seen;
    }
    rays += std::uint64_t(n);
    k *= double(seen) / n;
  }
  return float(k);
}

void Solver::computeLinks(std::size_t from) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(from, links_.size(), 64), [&](const tbb::blocked_range<std::size_t>& r) {
    std::uint64_t rays = 0;
    for (std::size_t l = r.begin(); l != r.end(); ++l) links_[l].k = linkFactor(links_[l], rays);
    rays_ += rays;
  });
  // Links that carry nothing unoccluded would cost a gather each for ever:
  // dropped. Those whose rays were all blocked stay: dropping them would bias
  // the solution low, since re-refinement could then no longer find the
  // parts of them that are visible.
  links_.erase(std::remove_if(links_.begin() + std::ptrdiff_t(from), links_.end(),
                              [](const Link& l) { return l.k < 0.0f; }),
               links_.end());
}

bool Solver::iterate(Solution& solution, int pass) {
  const SolveOptions& o = options_.solve;
  for (int it = 0;; ++it) {
    gather();
    double change = 0.0, size = 0.0;
    pushPull(tree_.root(), DVec3(0.0), change, size);
    pullSent(tree_.root());
    ++iteration_;
    // A NaN size would read as a zero residual: a non-finite B is a bug, never converged.
    if (!std::isfinite(change) || !std::isfinite(size)) {
      diverged_ = fmt::format("hierarchical radiosity: B became infinite or NaN at iteration {} of pass {} ({} links); "
                              "this is a bug",
                              iteration_, pass, links_.size());
      return false;
    }
    solution.residual = size > 0.0 ? std::sqrt(change / size) : 0.0;
    solution.iterations = iteration_;
    detail::record(solution, o,
                   {iteration_, solution.residual, std::numeric_limits<double>::quiet_NaN(), clock_.seconds()});
    status(fmt::format("pass {}, {} links, iteration {}, residual {:.2e} -> {:.0e}", pass, links_.size(), iteration_,
                       solution.residual, o.tolerance));
    keepState(solution, solution.residual < o.tolerance);
    if (solution.residual < o.tolerance) return true;
    if (detail::stopRequested(o, solution)) return false;
    if (it + 1 >= o.maxIterations) return false;
  }
}

Result<HierarchicalSolution> Solver::run() {
  HierarchicalSolution out;
  Solution& solution = out.solution;
  std::size_t largest = 0;
  bool solved = false;
  if (tree_.root() != kNoNode && threshold_ > 0.0) {
    for (int pass = 1; pass <= std::max(1, options_.passes); ++pass) {
      if (capped_) break;  // refining again would only hit the cap again
      auto start = std::chrono::steady_clock::now();
      status(fmt::format("pass {}: refining, {} links", pass, links_.size()));
      std::size_t firstNew = 0;
      if (pass == 1) {
        refine(tree_.root(), tree_.root());
      } else {
        // Re-refinement with the new B: links the oracle now rejects are replaced by finer ones.
        std::vector<Link> kept;
        kept.reserve(links_.size());
        std::vector<Link> old;
        old.swap(links_);
        for (const Link& l : old) {
          if ((refinable(l.receiver) || refinable(l.source)) && oracle(l.receiver, l.source) > threshold_)
            refine(l.receiver, l.source);
          else
            kept.push_back(l);
        }
        const bool changed = kept.size() != old.size();
        firstNew = kept.size();
        kept.insert(kept.end(), links_.begin(), links_.end());
        links_.swap(kept);
        if (!changed) break;
      }
      out.refineSeconds += since(start);
      start = std::chrono::steady_clock::now();
      status(fmt::format("pass {}: {} links, open area", pass, links_.size()));
      computeOpenFractions();
      status(fmt::format("pass {}: {} links, form factors", pass, links_.size()));
      computeLinks(firstNew);
      out.linkSeconds += since(start);
      sortLinks();
      setViews();
      normaliseRows();
      out_.assign(tree_.size(), DVec3(0.0));
      pullSent(tree_.root());
      largest = std::max(largest, tree_.bytes() + links_.capacity() * sizeof(Link) +
                                      offsets_.capacity() * sizeof(std::size_t) + 3 * b_.size() * sizeof(DVec3));
      b_.resize(tree_.size(), DVec3(0.0));
      total_.assign(tree_.size(), DVec3(0.0));
      shape_ = mix(mix(shape_ ^ tree_.size()) ^ links_.size());
      if (options_.onState) state_.passes.emplace_back();
      out.passes = pass;
      if (options_.start && std::size_t(pass) <= options_.start->passes.size()) {
        const Result<bool> done = replay(pass, solution);
        if (!done) return done.error();
        if (done.value()) {
          solved = true;
          continue;
        }
      }
      start = std::chrono::steady_clock::now();
      solved = iterate(solution, pass);
      out.solveSeconds += since(start);
      if (!solved) break;
    }
  } else {
    // Nothing emits: B = 0 is the solution.
    total_.assign(tree_.size(), DVec3(0.0));
    b_.assign(tree_.size(), DVec3(0.0));
    open_.assign(tree_.size(), 1.0);
    divisor_.assign(tree_.size(), 1.0);
    emission_.assign(tree_.size(), DVec3(0.0));
    solution.residual = 0.0;
    detail::record(solution, options_.solve, {0, 0.0, std::numeric_limits<double>::quiet_NaN(), 0.0});
  }
  if (!diverged_.empty()) return Error{diverged_};
  detail::finish(solution, options_.solve, "hierarchical radiosity");

  const std::vector<DVec3> direct = directIrradiance();
  std::vector<std::uint32_t> leafNode;
  out.mesh = tree_.leafMesh(roots_, leafNode);
  out.system.area.reserve(leafNode.size());
  for (const std::uint32_t i : leafNode) {
    const HierarchyNode& n = tree_[i];
    // The open part alone receives, so it holds all of the reflected light.
    const double f = divisor_[i];
    const double kept = f > 0.0 ? 1.0 / f : 0.0;
    out.system.area.push_back(n.area * f);
    out.system.reflectance.push_back(n.reflectance);
    out.system.emission.push_back(n.emission);
    solution.radiosity.push_back(f > 0.0 ? sent(i) : b_[i]);
    out.irradiance.push_back(total_[i] * kept);
    out.indirectIrradiance.push_back((total_[i] - direct[i]) * kept);
    if (options_.openFractions) out.openFraction.push_back(open_[i]);
  }
  out.links = links_.size();
  out.largestRowSum = largestRowSum_;
  if (capped_)
    out.warnings.push_back(fmt::format(
        "hierarchical radiosity: refinement stopped at {} links (the cap); the solution is coarser than "
        "epsilon {} asks: raise the cap or epsilon, or coarsen the element floor",
        options_.maxLinks, options_.epsilon));
  out.nodes = tree_.size();
  for (const Link& l : links_) out.clusterLinks += clusterLink(l);
  out.rays = rays_.load();
  out.bytes = largest;
  if (options_.onState) out.state = std::move(state_);
  return out;
}

}  // namespace

Result<HierarchicalSolution> solveHierarchical(const RadiosityMesh& roots, const RadiositySystem& system,
                                               const HierarchicalOptions& options) {
  if (roots.size() != system.size()) return Error{"hierarchical radiosity: the system does not match the mesh"};
  Solver solver(roots, system, options);
  return solver.run();
}

}  // namespace penumbra
