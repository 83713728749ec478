// End-to-end: a radiosity solve stopped by SIGINT or --time-limit leaves a
// checkpoint beside its first output, `--resume` continues it (Jacobi and
// Gauss-Seidel to the bytes of an uninterrupted solve, southwell within the
// tolerance), a checkpoint of another scene or other settings is refused
// naming what differs, and a solve killed at random moments leaves its output
// old or whole and its checkpoint loadable or absent.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/cli_runner.h"

namespace penumbra::test {
namespace {

namespace fs = std::filesystem;

const std::string kCornell = sourcePath("scenes/cornell-box.json");
const std::string kSolve = " --form-factors hemicube --hemicube-resolution 32 --max-element-area 20000 -q";

/// The CLI run with PENUMBRA_TEST_INTERRUPT_AFTER_ITERATIONS, which sends it
/// SIGINT once that iteration is reported (tools/penumbra/radiosity_command.cpp).
CliResult runInterruptedAt(int iteration, const std::string& arguments) {
  ::setenv("PENUMBRA_TEST_INTERRUPT_AFTER_ITERATIONS", std::to_string(iteration).c_str(), 1);
  CliResult r = runCli(arguments);
  ::unsetenv("PENUMBRA_TEST_INTERRUPT_AFTER_ITERATIONS");
  return r;
}

/// The report's rows without their seconds: iteration and residual.
std::vector<std::string> iterationsAndResiduals(const std::string& csv) {
  std::vector<std::string> rows;
  std::istringstream lines(csv);
  for (std::string line; std::getline(lines, line);) {
    const std::size_t second = line.find(',', line.find(',') + 1);
    rows.push_back(line.substr(0, second));
  }
  return rows;
}

/// b_r, b_g, b_b of every row of a --patches file.
std::vector<double> radiosities(const std::string& csv) {
  std::vector<double> out;
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);  // the header
  while (std::getline(lines, line)) {
    std::vector<std::string> fields;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) fields.push_back(cell);
    for (int c = 14; c < 17; ++c) out.push_back(std::stod(fields.at(std::size_t(c))));
  }
  return out;
}

TEST(RadiosityResume, JacobiAndGaussSeidelContinueToTheBytesOfAnUninterruptedSolve) {
  TempDir dir("radiosity-resume-bytes");
  for (const std::string solver : {"jacobi", "gauss-seidel"}) {
    const std::string flags = kSolve + " --solver " + solver + " --tolerance 1e-9";
    const auto outputs = [&](const std::string& name) {
      return " --patches " + (dir / (name + ".csv")).string() + " --report " + (dir / (name + "-report.csv")).string();
    };
    CliResult r = runCli("radiosity " + kCornell + flags + outputs("ref"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const std::string reference = readBytes(dir / "ref.csv");
    const std::vector<std::string> referenceReport = iterationsAndResiduals(readBytes(dir / "ref-report.csv"));
    ASSERT_GT(referenceReport.size(), 8u);
    const int iterations = int(referenceReport.size()) - 2;  // the header and iteration 0
    const fs::path checkpoint = dir / "out.csv.penumbra-checkpoint";
    for (const int stop : {0, 3, iterations - 1}) {
      const std::string what = solver + " stopped at iteration " + std::to_string(stop);
      r = runInterruptedAt(stop, "radiosity " + kCornell + flags + outputs("out"));
      ASSERT_EQ(r.exitCode, 130) << what << r.output;
      EXPECT_NE(r.output.find("--resume " + checkpoint.string()), std::string::npos) << what << r.output;
      ASSERT_TRUE(fs::exists(checkpoint)) << what;
      EXPECT_NE(readBytes(dir / "out.csv"), reference) << what << ": the interrupted iterate is not the solution";
      r = runCli("radiosity " + kCornell + flags + outputs("out") + " --resume " + checkpoint.string());
      ASSERT_EQ(r.exitCode, 0) << what << r.output;
      EXPECT_EQ(readBytes(dir / "out.csv"), reference) << what;
      EXPECT_EQ(iterationsAndResiduals(readBytes(dir / "out-report.csv")), referenceReport) << what;
      EXPECT_FALSE(fs::exists(checkpoint)) << what << ": a finished solve leaves no checkpoint";
    }
  }
}

TEST(RadiosityResume, HierarchicalRebuildsItsLinksAndContinuesToTheSameBytes) {
  TempDir dir("radiosity-resume-hierarchical");
  const std::string flags = " --solver hierarchical --max-element-area 20000 --tolerance 1e-8 -q";
  CliResult r = runCli("radiosity " + kCornell + flags + " --patches " + (dir / "ref.csv").string() + " --stats " +
                       (dir / "ref.json").string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const nlohmann::json ref = nlohmann::json::parse(readBytes(dir / "ref.json"));
  const int iterations = ref["solver"]["iterations"];
  ASSERT_GT(iterations, 4);
  const fs::path out = dir / "out.csv", checkpoint = dir / "out.csv.penumbra-checkpoint";
  const std::string solve = "radiosity " + kCornell + flags + " --patches " + out.string() + " --stats " +
                            (dir / "out.json").string();
  for (const int stop : {2, iterations - 1}) {
    r = runInterruptedAt(stop, solve);
    ASSERT_EQ(r.exitCode, 130) << r.output;
    ASSERT_TRUE(fs::exists(checkpoint));
    r = runCli(solve + " --resume " + checkpoint.string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_EQ(readBytes(out), readBytes(dir / "ref.csv")) << "stopped at " << stop;
    const nlohmann::json stats = nlohmann::json::parse(readBytes(dir / "out.json"));
    EXPECT_EQ(stats["solver"]["iterations"], iterations);
    EXPECT_EQ(stats["hierarchical"]["links"], ref["hierarchical"]["links"]);
    EXPECT_EQ(stats["hierarchical"]["nodes"], ref["hierarchical"]["nodes"]);
    EXPECT_FALSE(fs::exists(checkpoint));
  }
}

TEST(RadiosityResume, SouthwellContinuesToTheSameSolutionWithinTheTolerance) {
  TempDir dir("radiosity-resume-southwell");
  const double tolerance = 1e-7;
  const std::string flags = kSolve + " --solver southwell --tolerance 1e-7";
  CliResult r = runCli("radiosity " + kCornell + flags + " --patches " + (dir / "ref.csv").string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const std::vector<double> reference = radiosities(readBytes(dir / "ref.csv"));
  double largest = 0.0;
  for (double b : reference) largest = std::max(largest, b);
  const fs::path out = dir / "out.csv", checkpoint = dir / "out.csv.penumbra-checkpoint";
  r = runInterruptedAt(1, "radiosity " + kCornell + flags + " --patches " + out.string());
  ASSERT_EQ(r.exitCode, 130) << r.output;
  r = runCli("radiosity " + kCornell + flags + " --patches " + out.string() + " --resume " + checkpoint.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const std::vector<double> resumed = radiosities(readBytes(out));
  ASSERT_EQ(resumed.size(), reference.size());
  for (std::size_t i = 0; i < resumed.size(); ++i)
    EXPECT_NEAR(resumed[i], reference[i], 10 * tolerance * largest) << "value " << i;
}

TEST(RadiosityResume, TheTimeLimitStopsWithACheckpointAndExitsZero) {
  TempDir dir("radiosity-time-limit");
  const std::string flags = kSolve + " --tolerance 1e-9 --stats " + (dir / "stats.json").string();
  CliResult r = runCli("radiosity " + kCornell + flags + " --patches " + (dir / "ref.csv").string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const fs::path out = dir / "out.csv", checkpoint = dir / "out.csv.penumbra-checkpoint";
  // Any limit is past by the first iteration's report: the solve stops at iteration 0.
  r = runCli("radiosity " + kCornell + flags + " --patches " + out.string() + " --time-limit 1e-6");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("0 iterations"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("time limit"), std::string::npos) << r.output;
  const nlohmann::json stats = nlohmann::json::parse(readBytes(dir / "stats.json"));
  EXPECT_EQ(stats["solver"]["partial"], "time limit") << stats.dump(2);
  EXPECT_EQ(stats["output"]["checkpoint"], checkpoint.string()) << stats.dump(2);
  ASSERT_TRUE(fs::exists(checkpoint));
  r = runCli("radiosity " + kCornell + flags + " --patches " + out.string() + " --resume " + checkpoint.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(readBytes(out), readBytes(dir / "ref.csv"));
}

TEST(RadiosityResume, AnotherSceneOrOtherSettingsAreRefusedNamingWhatDiffers) {
  TempDir dir("radiosity-resume-refused");
  const fs::path out = dir / "out.csv", checkpoint = dir / "out.csv.penumbra-checkpoint";
  const std::string solve = "radiosity " + kCornell + kSolve + " --tolerance 1e-9 --patches " + out.string();
  CliResult r = runInterruptedAt(2, solve);
  ASSERT_EQ(r.exitCode, 130) << r.output;
  const std::string resume = " --resume " + checkpoint.string();

  r = runCli("radiosity " + kCornell + " --form-factors hemicube --hemicube-resolution 32 --max-element-area 10000 -q "
             "--patches " + out.string() + resume);
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("radiosity.max_element_area: the checkpoint's is '20000', this command's '10000'"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(checkpoint.string()), std::string::npos) << r.output;

  r = runCli(solve + " --solver southwell" + resume);
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("radiosity.solver: the checkpoint's is 'jacobi', this command's 'southwell'"),
            std::string::npos)
      << r.output;

  r = runCli(solve + " --set radiosity.raycast_samples=4" + resume);
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("set: the checkpoint's is 'none'"), std::string::npos) << r.output;

  // The same scene text with one byte more is another scene.
  const fs::path copy = dir / "cornell-copy.json";
  std::ofstream(copy, std::ios::binary) << readBytes(kCornell) << "\n";
  r = runCli("radiosity " + copy.string() + kSolve + " --tolerance 1e-9 --patches " + out.string() + resume);
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("scene_hash: the checkpoint's is"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("radiosity.max_element_area"), std::string::npos) << "only what differs: " << r.output;

  // What may change: the tolerance and the iteration limit.
  r = runCli("radiosity " + kCornell + kSolve + " --tolerance 1e-7 --max-iterations 500 --patches " + out.string() +
             resume);
  EXPECT_EQ(r.exitCode, 0) << r.output;

  // A damaged checkpoint, a render's, and adaptive subdivision, which solves on new meshes.
  std::ofstream(dir / "bad", std::ios::binary) << "penumbra render checkpoint\nversion 1\n";
  r = runCli(solve + " --resume " + (dir / "bad").string());
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("a checkpoint of 'penumbra render'"), std::string::npos) << r.output;
  r = runCli("radiosity " + kCornell + kSolve + " --adaptive-threshold 0.5 --patches " + out.string() +
             " --checkpoint-every 5");
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("not available with adaptive subdivision"), std::string::npos) << r.output;
  r = runCli("radiosity " + kCornell + kSolve + " --checkpoint-every 5");
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("beside the first output"), std::string::npos) << r.output;
}

/// The Cornell box closed by a front wall, every surface reflecting 0.99: a
/// slow solve (the residual falls as about 0.99 per iteration).
fs::path closedSlowBox(const TempDir& dir) {
  nlohmann::json scene = nlohmann::json::parse(readBytes(kCornell));
  for (auto& [name, material] : scene["materials"].items()) material["diffuse"] = {0.99, 0.99, 0.99};
  scene["objects"].push_back({{"type", "quad"},
                              {"name", "front"},
                              {"material", "white"},
                              {"vertices", {{0, 0, 0}, {556, 0, 0}, {556, 548.8, 0}, {0, 548.8, 0}}}});
  const fs::path file = dir / "closed.json";
  std::ofstream(file) << scene.dump();
  return file;
}

/// The iteration a radiosity checkpoint stands at, from its header.
int checkpointIteration(const fs::path& file) {
  const std::string text = readBytes(file);
  const std::size_t at = text.find("\niteration ");
  return at == std::string::npos ? -1 : std::stoi(text.substr(at + 11));
}

TEST(RadiosityResume, SigtermStopsWithACheckpointThatContinuesToTheSameBytes) {
  TempDir dir("radiosity-sigterm");
  const fs::path scene = closedSlowBox(dir);
  const fs::path out = dir / "out.csv", checkpoint = dir / "out.csv.penumbra-checkpoint";
  const std::string solve = "radiosity " + scene.string() + kSolve + " --tolerance 1e-300";
  // The first periodic checkpoint says the solve is iterating.
  const pid_t pid =
      startCli(solve + " --max-iterations 1000000 --checkpoint-every 0.000001 --patches " + out.string(), dir / "log.txt");
  const auto started = std::chrono::steady_clock::now();
  while (!fs::exists(checkpoint) && std::chrono::steady_clock::now() - started < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(pid, SIGTERM);
  ASSERT_EQ(waitForCli(pid), 130) << readBytes(dir / "log.txt");
  EXPECT_NE(readBytes(dir / "log.txt").find("(interrupted: the files hold this iterate)"), std::string::npos)
      << readBytes(dir / "log.txt");
  const int stoppedAt = checkpointIteration(checkpoint);
  ASSERT_GT(stoppedAt, 0);
  // Continued to an iteration limit past it, against a solve to the same limit never stopped.
  const std::string limited = solve + " --max-iterations " + std::to_string(stoppedAt + 300);
  CliResult r = runCli(limited + " --patches " + (dir / "ref.csv").string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  r = runCli(limited + " --patches " + out.string() + " --resume " + checkpoint.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(readBytes(out), readBytes(dir / "ref.csv")) << "stopped at iteration " << stoppedAt;
  // The iteration limit leaves a checkpoint, which a higher limit continues.
  EXPECT_EQ(checkpointIteration(checkpoint), stoppedAt + 300);
}

TEST(RadiosityResume, ASolveKilledAtRandomMomentsLeavesItsOutputOldOrWholeAndItsCheckpointLoadable) {
  TempDir dir("radiosity-kill");
  const fs::path out = dir / "out.csv", checkpoint = dir / "out.csv.penumbra-checkpoint";
  // A finer mesh, a checkpoint after every iteration and a tolerance that
  // takes hundreds of iterations: kills fall in the form factors, between
  // checkpoints, in their writing and in the output's.
  const std::string flags = " --form-factors hemicube --hemicube-resolution 32 --max-element-area 2500 -q "
                            "--tolerance 1e-13 --checkpoint-every 0.000001 --patches " + out.string();
  const std::string solve = "radiosity " + kCornell + flags;
  const auto started = std::chrono::steady_clock::now();
  ASSERT_EQ(waitForCli(startCli(solve, dir / "log.txt")), 0) << readBytes(dir / "log.txt");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const std::string reference = readBytes(out);
  ASSERT_FALSE(fs::exists(checkpoint)) << "a finished solve leaves no checkpoint";

  // Seeded, so that a failure can be repeated; PENUMBRA_TEST_KILL_SEED tries other moments.
  const char* seedText = std::getenv("PENUMBRA_TEST_KILL_SEED");
  const unsigned seed = seedText ? unsigned(std::strtoul(seedText, nullptr, 10)) : 2026u;
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> moment(0.0, seconds);
  const std::string oldOutput = "an older patches file\n";
  int withCheckpoint = 0, afterTheOutput = 0;
  for (int trial = 0; trial < 8; ++trial) {
    std::ofstream(out, std::ios::binary) << oldOutput;
    fs::remove(checkpoint);
    const double at = moment(random);
    const pid_t pid = startCli(solve, dir / "log.txt");
    std::this_thread::sleep_for(std::chrono::duration<double>(at));
    ::kill(pid, SIGKILL);
    waitForCli(pid);
    const std::string what = "killed at " + std::to_string(at) + " s of " + std::to_string(seconds) + " (seed " +
                             std::to_string(seed) + ", trial " + std::to_string(trial) + ")";
    const std::string output = readBytes(out);
    EXPECT_TRUE(output == oldOutput || output == reference) << what << ": a truncated or mixed output";
    if (output == reference) ++afterTheOutput;
    if (!fs::exists(checkpoint)) continue;
    ++withCheckpoint;
    // Loadable, and continued to the uninterrupted solve's bytes.
    CliResult r = runCli(solve + " --resume " + checkpoint.string());
    ASSERT_EQ(r.exitCode, 0) << what << r.output;
    EXPECT_EQ(readBytes(out), reference) << what;
  }
  RecordProperty("kills_that_left_a_checkpoint", withCheckpoint);
  RecordProperty("kills_after_the_output", afterTheOutput);
}

}  // namespace
}  // namespace penumbra::test
