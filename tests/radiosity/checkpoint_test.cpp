// Continuing a stopped solve (radiosity/checkpoint.h, SolveOptions::start):
// the same iterates and iteration count as an uninterrupted solve for Jacobi
// and Gauss-Seidel, the same solution within the tolerance for southwell; the
// checkpoint file round trip and every way a file is refused.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "engine/checkpoint_file.h"
#include "radiosity/checkpoint.h"
#include "radiosity/form_factors.h"
#include "radiosity/solver.h"
#include "test_meshes.h"

namespace penumbra {
namespace {

namespace fs = std::filesystem;

const RadiosityMesh& cubeMesh() {
  static const RadiosityMesh mesh = test::closedCube(3);
  return mesh;
}

const FormFactorMatrix& cubeFormFactors() {
  static const FormFactorMatrix f = [] {
    FormFactorOptions options;
    options.hemicubeResolution = 64;
    Result<std::unique_ptr<FormFactorMethod>> m = makeFormFactorMethod(FormFactorKind::Hemicube, cubeMesh(), options);
    FormFactorCounters counters;
    return computeFormFactorMatrix(*m.value(), cubeMesh().size(), counters);
  }();
  return f;
}

/// Emission on one face only and reflectances that differ per element and
/// channel, so that the iterates are not all alike.
RadiositySystem unevenSystem() {
  RadiositySystem s = test::uniformSystem(cubeMesh(), 0.0, 0.0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double t = double(i) / double(s.size());
    s.reflectance[i] = DVec3(0.5 + 0.4 * t, 0.9 - 0.3 * t, 0.7);
    s.emission[i] = cubeMesh().elements[i].patch == 1 ? DVec3(1.0, 2.0, 0.5) : DVec3(0.0);
  }
  return s;
}

enum class Kind { Jacobi, GaussSeidel, Southwell };

Result<Solution> solve(Kind kind, const RadiositySystem& system, const SolveOptions& options) {
  if (kind == Kind::Jacobi) return solveJacobi(system, cubeFormFactors(), options);
  if (kind == Kind::GaussSeidel) return solveGaussSeidel(system, cubeFormFactors(), options);
  DenseColumns columns(cubeFormFactors());
  return solveSouthwell(system, columns, options);
}

/// The state after a cancellation at iteration k, copied out of the solution.
SolveStart stoppedAt(Kind kind, const RadiositySystem& system, int k, double tolerance) {
  CancelToken token;
  SolveOptions options;
  options.tolerance = tolerance;
  options.cancel = &token;
  options.onIteration = [&](const IterationReport& r) {
    if (r.iteration == k) token.request();
  };
  Result<Solution> s = solve(kind, system, options);
  EXPECT_TRUE(s.ok());
  // At the last iteration the solve converges before it looks at the request.
  EXPECT_TRUE(s->cancelled || s->converged);
  EXPECT_EQ(s->iterations, k);
  const SolveStateView v = stateOf(s.value());
  return SolveStart{v.iteration, v.seconds, {v.radiosity.begin(), v.radiosity.end()},
                    {v.unshot.begin(), v.unshot.end()}, {v.reports.begin(), v.reports.end()}};
}

TEST(SolveStart, JacobiAndGaussSeidelContinueBitForBit) {
  const RadiositySystem system = unevenSystem();
  for (Kind kind : {Kind::Jacobi, Kind::GaussSeidel}) {
    SolveOptions options;
    options.tolerance = 1e-10;
    Result<Solution> whole = solve(kind, system, options);
    ASSERT_TRUE(whole.ok());
    ASSERT_TRUE(whole->converged);
    ASSERT_GT(whole->iterations, 6);
    for (int k : {0, 1, 5, whole->iterations - 1, whole->iterations}) {
      const SolveStart start = stoppedAt(kind, system, k, options.tolerance);
      ASSERT_EQ(start.iteration, k);
      ASSERT_EQ(start.reports.size(), std::size_t(k));
      SolveOptions resumed = options;
      resumed.start = &start;
      int first = -1;
      resumed.onIteration = [&](const IterationReport& r) {
        if (first < 0) first = r.iteration;
      };
      Result<Solution> rest = solve(kind, system, resumed);
      ASSERT_TRUE(rest.ok());
      EXPECT_EQ(first, k) << "the continued solve measures the stopped iterate again, under its number";
      EXPECT_TRUE(rest->converged);
      EXPECT_EQ(rest->iterations, whole->iterations) << "stopped at " << k;
      ASSERT_EQ(rest->reports.size(), whole->reports.size());
      for (std::size_t r = 0; r < rest->reports.size(); ++r) {
        EXPECT_EQ(rest->reports[r].iteration, whole->reports[r].iteration);
        EXPECT_EQ(rest->reports[r].residual, whole->reports[r].residual);
      }
      ASSERT_EQ(rest->radiosity.size(), whole->radiosity.size());
      for (std::size_t i = 0; i < rest->radiosity.size(); ++i)
        ASSERT_EQ(rest->radiosity[i], whole->radiosity[i]) << "element " << i << ", stopped at " << k;
    }
  }
}

TEST(SolveStart, SouthwellContinuesToTheSameSolution) {
  const RadiositySystem system = unevenSystem();
  SolveOptions options;
  options.tolerance = 1e-8;
  Result<Solution> whole = solve(Kind::Southwell, system, options);
  ASSERT_TRUE(whole.ok());
  ASSERT_TRUE(whole->converged);
  double size = 0.0;
  for (const DVec3& b : whole->radiosity) size = std::max(size, std::max(b.x, std::max(b.y, b.z)));
  for (int k : {0, 1, 2}) {
    const SolveStart start = stoppedAt(Kind::Southwell, system, k, options.tolerance);
    ASSERT_EQ(start.unshot.size(), system.size());
    SolveOptions resumed = options;
    resumed.start = &start;
    Result<Solution> rest = solve(Kind::Southwell, system, resumed);
    ASSERT_TRUE(rest.ok());
    EXPECT_TRUE(rest->converged);
    for (std::size_t i = 0; i < rest->radiosity.size(); ++i)
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(rest->radiosity[i][c], whole->radiosity[i][c], 10 * options.tolerance * size) << "element " << i;
  }
  // Southwell continues from B and dB: a start without the unshot part is refused.
  SolveStart noUnshot = stoppedAt(Kind::Southwell, system, 1, options.tolerance);
  noUnshot.unshot.clear();
  options.start = &noUnshot;
  Result<Solution> refused = solve(Kind::Southwell, system, options);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("unshot"), std::string::npos) << refused.error().message;
}

TEST(SolveStart, AStartOfAnotherSizeIsRefused) {
  const RadiositySystem system = unevenSystem();
  SolveStart start;
  start.radiosity.assign(system.size() + 1, DVec3(1.0));
  SolveOptions options;
  options.start = &start;
  Result<Solution> s = solveJacobi(system, cubeFormFactors(), options);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find(std::to_string(system.size() + 1) + " elements"), std::string::npos)
      << s.error().message;
}

TEST(SolveStart, OnStateSeesEveryIterateBeforeItsResidual) {
  const RadiositySystem system = unevenSystem();
  SolveOptions options;
  options.tolerance = 1e-6;
  std::vector<int> seen;
  options.onState = [&](const SolveStateView& v) {
    seen.push_back(v.iteration);
    EXPECT_EQ(v.radiosity.size(), system.size());
    EXPECT_EQ(v.reports.size(), std::size_t(v.iteration));
  };
  Result<Solution> s = solveJacobi(system, cubeFormFactors(), options);
  ASSERT_TRUE(s.ok());
  ASSERT_EQ(seen.size(), std::size_t(s->iterations));
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], int(i) + 1);
}

class CheckpointFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("penumbra-radiosity-checkpoint-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
            "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void spit(const fs::path& file, const std::string& bytes) { std::ofstream(file, std::ios::binary) << bytes; }

TEST_F(CheckpointFileTest, RoundTripsEveryValue) {
  const SolveStart start = stoppedAt(Kind::Southwell, unevenSystem(), 2, 1e-8);
  RadiositySettings settings;
  settings.solver = SolverKind::Southwell;
  const CheckpointIdentity identity = radiosityIdentity(settings, 7);
  const fs::path file = dir_ / "out.csv.penumbra-checkpoint";
  ASSERT_TRUE(writeRadiosityCheckpoint(file, identity, SolverKind::Southwell, start.view()).ok());
  Result<RadiosityCheckpoint> read = readRadiosityCheckpoint(file);
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->identity, identity);
  EXPECT_EQ(read->solver, "southwell");
  EXPECT_EQ(read->state.iteration, start.iteration);
  EXPECT_EQ(read->state.seconds, start.seconds);
  EXPECT_EQ(read->state.radiosity, start.radiosity);
  EXPECT_EQ(read->state.unshot, start.unshot);
  ASSERT_EQ(read->state.reports.size(), start.reports.size());
  for (std::size_t r = 0; r < start.reports.size(); ++r) {
    EXPECT_EQ(read->state.reports[r].iteration, start.reports[r].iteration);
    EXPECT_EQ(read->state.reports[r].residual, start.reports[r].residual);
    EXPECT_EQ(read->state.reports[r].unshot, start.reports[r].unshot);
    EXPECT_EQ(read->state.reports[r].seconds, start.reports[r].seconds);
  }
  EXPECT_EQ(std::vector<std::string>{"out.csv.penumbra-checkpoint"},
            [&] {
              std::vector<std::string> names;
              for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
              return names;
            }());
}

TEST_F(CheckpointFileTest, EveryDamagedFileIsRefusedByName) {
  const SolveStart start = stoppedAt(Kind::Jacobi, unevenSystem(), 3, 1e-8);
  const fs::path file = dir_ / "good";
  ASSERT_TRUE(writeRadiosityCheckpoint(file, radiosityIdentity({}, 1), SolverKind::Jacobi, start.view()).ok());
  const std::string good = slurp(file);
  const auto refusal = [&](const std::string& bytes) {
    const fs::path bad = dir_ / "bad";
    spit(bad, bytes);
    Result<RadiosityCheckpoint> read = readRadiosityCheckpoint(bad);
    EXPECT_FALSE(read.ok());
    const std::string message = read.ok() ? std::string() : read.error().message;
    EXPECT_NE(message.find(bad.string()), std::string::npos) << message;
    EXPECT_NE(message.find("without --resume"), std::string::npos) << message;
    return message;
  };
  // Truncated anywhere: in the header, in the payload, in the checksum.
  for (std::size_t keep : {std::size_t(0), std::size_t(10), good.size() / 3, good.size() / 2, good.size() - 9,
                           good.size() - 1})
    EXPECT_NE(refusal(good.substr(0, keep)), "") << keep;
  // One byte altered in the payload: the checksum catches it.
  std::string altered = good;
  altered[good.size() - 20] ^= 0x10;
  EXPECT_NE(refusal(altered).find("checksum"), std::string::npos);
  EXPECT_NE(refusal("not a checkpoint at all").find("not a penumbra radiosity checkpoint"), std::string::npos);
  EXPECT_NE(refusal("penumbra render checkpoint\nversion 1\n").find("'penumbra render'"), std::string::npos);
  std::string otherVersion = good;
  otherVersion.replace(otherVersion.find("version 1"), 9, "version 9");
  EXPECT_NE(refusal(otherVersion).find("format version 9"), std::string::npos);
  // A header whose counts disagree with its payload, with a correct checksum.
  CheckpointFile lying;
  lying.fields = {{"solver", "jacobi"}, {"elements", "1000000000"}, {"iteration", "1"}, {"seconds", "0"},
                  {"reports", "0"}, {"unshot", "0"}};
  lying.payload.assign(48, 0);
  ASSERT_TRUE(writeCheckpointFile(dir_ / "lying", "radiosity", kRadiosityCheckpointVersion, lying).ok());
  EXPECT_NE(refusal(slurp(dir_ / "lying")).find("do not fill"), std::string::npos);
  Result<RadiosityCheckpoint> missing = readRadiosityCheckpoint(dir_ / "absent");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("no such checkpoint"), std::string::npos);
}

TEST(RadiosityIdentity, ADifferenceIsNamedWithBothValues) {
  RadiositySettings a, b;
  b.maxElementEdge = 0.25;
  b.tolerance = 1e-9;  // may change: a solve may continue to a tighter tolerance
  b.maxIterations = 5;
  EXPECT_TRUE(checkSameSolve(radiosityIdentity(a, 1), radiosityIdentity(a, 1)).ok());
  const Status s = checkSameSolve(radiosityIdentity(a, 1), radiosityIdentity(b, 1));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("radiosity.max_element_edge: the checkpoint's is '0', this command's '0.25'"),
            std::string::npos)
      << s.message();
  EXPECT_EQ(s.message().find("tolerance"), std::string::npos) << s.message();
  EXPECT_EQ(s.message().find("max_iterations"), std::string::npos) << s.message();
  const Status seed = checkSameSolve(radiosityIdentity(a, 1), radiosityIdentity(a, 2));
  ASSERT_FALSE(seed.ok());
  EXPECT_NE(seed.message().find("seed: the checkpoint's is '1', this command's '2'"), std::string::npos);
}

}  // namespace
}  // namespace penumbra
