// Continuing a stopped hierarchical solve (HierarchicalOptions::start): the
// links are rebuilt from the B of each finished pass, the rebuilt hierarchy
// has the stopped one's shape, and the solve ends with the uninterrupted
// one's leaves, B and iteration count, bit for bit; a state of another
// hierarchy is refused.
#include <gtest/gtest.h>

#include "radiosity/hierarchical.h"
#include "tests/radiosity/test_meshes.h"

namespace penumbra {
namespace {

HierarchicalOptions options() {
  HierarchicalOptions o;
  o.floor.edge = 1.0 / 8;
  o.solve.tolerance = 1e-9;
  o.solve.maxIterations = 5000;
  return o;
}

/// The closed unit cube, one face emitting, the others reflecting 0.7: more
/// than one refinement pass.
RadiositySystem cubeWithLight(const RadiosityMesh& mesh) {
  RadiositySystem s = test::uniformSystem(mesh, 0.7, 0.0);
  for (std::size_t e = 0; e < mesh.size(); ++e)
    if (mesh.elements[e].patch == 0) s.emission[e] = DVec3(1.0, 0.5, 0.25);
  return s;
}

/// The state of a solve cancelled once iteration `k` is reported.
HierarchicalState stoppedAt(const RadiosityMesh& roots, const RadiositySystem& system, int k) {
  CancelToken token;
  HierarchicalOptions o = options();
  o.solve.cancel = &token;
  o.solve.onIteration = [&](const IterationReport& r) {
    if (r.iteration == k) token.request();
  };
  o.onState = [](const HierarchicalState&) {};
  Result<HierarchicalSolution> s = solveHierarchical(roots, system, o);
  EXPECT_TRUE(s.ok());
  EXPECT_TRUE(s->solution.cancelled);
  EXPECT_TRUE(s->state.has_value());
  return s->state.value_or(HierarchicalState{});
}

TEST(HierarchicalResume, ContinuesToTheUninterruptedSolutionBitForBit) {
  const RadiosityMesh roots = test::closedCube(1);
  const RadiositySystem system = cubeWithLight(roots);
  // Its last state is also taken: it must say the last pass is done.
  HierarchicalState last;
  HierarchicalOptions o = options();
  o.onState = [&](const HierarchicalState& s) { last = s; };
  Result<HierarchicalSolution> whole = solveHierarchical(roots, system, o);
  ASSERT_TRUE(whole.ok());
  ASSERT_TRUE(whole->solution.converged);
  ASSERT_GE(whole->passes, 2) << "the test needs re-refinement";
  ASSERT_TRUE(whole->state.has_value());
  EXPECT_TRUE(whole->state->lastPassDone);
  EXPECT_EQ(whole->state->shape, last.shape);
  const int iterations = whole->solution.iterations;
  // Iterations in the first pass, in a later one and at the very end.
  for (int k : {1, iterations / 2, iterations - 1}) {
    const HierarchicalState state = stoppedAt(roots, system, k);
    ASSERT_EQ(state.iteration, k);
    ASSERT_EQ(state.reports.size(), std::size_t(k));
    HierarchicalOptions resumed = options();
    resumed.start = &state;
    Result<HierarchicalSolution> rest = solveHierarchical(roots, system, resumed);
    ASSERT_TRUE(rest.ok()) << rest.error().message;
    EXPECT_TRUE(rest->solution.converged);
    EXPECT_EQ(rest->solution.iterations, iterations) << "stopped at " << k;
    EXPECT_EQ(rest->passes, whole->passes);
    EXPECT_EQ(rest->nodes, whole->nodes);
    EXPECT_EQ(rest->links, whole->links);
    ASSERT_EQ(rest->solution.reports.size(), whole->solution.reports.size());
    for (std::size_t r = 0; r < rest->solution.reports.size(); ++r)
      EXPECT_EQ(rest->solution.reports[r].residual, whole->solution.reports[r].residual) << r;
    ASSERT_EQ(rest->solution.radiosity.size(), whole->solution.radiosity.size());
    for (std::size_t i = 0; i < rest->solution.radiosity.size(); ++i) {
      ASSERT_EQ(rest->solution.radiosity[i], whole->solution.radiosity[i]) << "leaf " << i << ", stopped at " << k;
      ASSERT_EQ(rest->irradiance[i], whole->irradiance[i]) << "leaf " << i << ", stopped at " << k;
    }
  }
  // From the finished solve's own last state: nothing is left to iterate.
  HierarchicalOptions again = options();
  again.start = &*whole->state;
  Result<HierarchicalSolution> done = solveHierarchical(roots, system, again);
  ASSERT_TRUE(done.ok()) << done.error().message;
  EXPECT_EQ(done->solution.iterations, iterations);
  EXPECT_EQ(done->solution.radiosity, whole->solution.radiosity);
}

TEST(HierarchicalResume, AStateOfAnotherHierarchyIsRefused) {
  const RadiosityMesh roots = test::closedCube(1);
  const RadiositySystem system = cubeWithLight(roots);
  HierarchicalState state = stoppedAt(roots, system, 3);
  ASSERT_FALSE(state.passes.empty());
  HierarchicalState otherShape = state;
  otherShape.shape ^= 1;
  HierarchicalOptions o = options();
  o.start = &otherShape;
  Result<HierarchicalSolution> s = solveHierarchical(roots, system, o);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("is not the one the solve to continue had"), std::string::npos)
      << s.error().message;
  HierarchicalState otherSize = state;
  otherSize.passes.back().push_back(DVec3(0.0));
  o.start = &otherSize;
  s = solveHierarchical(roots, system, o);
  ASSERT_FALSE(s.ok());
  // Another floor refines another hierarchy.
  HierarchicalOptions finer = options();
  finer.floor.edge = 1.0 / 16;
  finer.start = &state;
  s = solveHierarchical(roots, system, finer);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("nodes"), std::string::npos) << s.error().message;
}

}  // namespace
}  // namespace penumbra
