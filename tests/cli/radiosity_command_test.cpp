// End-to-end: `penumbra radiosity` solves the shipped Cornell box and writes
// the files of the contract; impossible requests end with one clear message.
#include <filesystem>

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/cli_runner.h"
#include "engine/image_io.h"

namespace penumbra::test {
namespace {

std::string readText(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string firstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

TEST(RadiosityCommand, CornellBoxWritesTheContractFiles) {
  TempDir dir("radiosity-cornell");
  const std::string args = "radiosity " + sourcePath("scenes/cornell-box.json") +
                           " --form-factors analytic --solver gauss-seidel --tolerance 1e-6 --max-element-area 20000" +
                           " --report " + (dir / "report.csv").string() + " --patches " + (dir / "patches.csv").string() +
                           " --matrix " + (dir / "matrix.csv").string() + " --stats " + (dir / "stats.json").string();
  CliResult r = runCli(args);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(firstLine(readText(dir / "report.csv")), "iteration,residual,unshot,seconds");
  const std::string patches = readText(dir / "patches.csv");
  const std::string columns = "id,area,cx,cy,cz,nx,ny,nz,rho_r,rho_g,rho_b,e_r,e_g,e_b,b_r,b_g,b_b";
  EXPECT_EQ(firstLine(patches).substr(0, columns.size()), columns);
  EXPECT_EQ(firstLine(readText(dir / "matrix.csv")), "i,j,f");

  const nlohmann::json stats = nlohmann::json::parse(readText(dir / "stats.json"));
  EXPECT_EQ(stats["solver"]["converged"], 1);
  EXPECT_LT(stats["solver"]["residual"].get<double>(), 1e-6);
  EXPECT_EQ(stats["form_factors"]["negative"], 0);
  EXPECT_EQ(stats["form_factors"]["not_finite"], 0);
  EXPECT_LE(stats["form_factors"]["max_row_sum"].get<double>(), 1.001);
  EXPECT_EQ(stats["device"], "cpu");
  const std::int64_t elements = stats["mesh"]["elements"];
  EXPECT_EQ(std::count(patches.begin(), patches.end(), '\n'), elements + 1);
  // Power balance through the figures: emitted = absorbed + escaped.
  const double emitted = stats["energy"]["emitted"], absorbed = stats["energy"]["absorbed"],
               escaped = stats["energy"]["escaped"];
  EXPECT_NEAR(absorbed + escaped, emitted, 1e-4 * emitted);
}

TEST(RadiosityCommand, ProgressiveRefinementReportsUnshotEnergy) {
  TempDir dir("radiosity-southwell");
  CliResult r = runCli("radiosity " + sourcePath("scenes/cornell-box.json") +
                       " --solver southwell --hemicube-resolution 32 --max-element-area 20000 -q --report " +
                       (dir / "report.csv").string() + " -o " + (dir / "cornell.png").string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_GT(std::filesystem::file_size(dir / "cornell.png"), 1000u);
  std::istringstream rows(readText(dir / "report.csv"));
  std::string line;
  std::getline(rows, line);
  double previous = 2.0;
  int count = 0;
  while (std::getline(rows, line)) {
    std::istringstream fields(line);
    std::string iteration, residual, unshot;
    std::getline(fields, iteration, ',');
    std::getline(fields, residual, ',');
    std::getline(fields, unshot, ',');
    const double u = std::stod(unshot);  // a fraction of the emitted power, falling
    EXPECT_LE(u, previous);
    previous = u;
    ++count;
  }
  EXPECT_GT(count, 1);
  EXPECT_LT(previous, 0.05);
}

TEST(RadiosityCommand, AdaptiveSubdivisionReportsWhatEachPassAdded) {
  TempDir dir("radiosity-adaptive");
  const std::string base = "radiosity " + sourcePath("scenes/cornell-box.json") +
                           " --hemicube-resolution 32 --max-element-area 20000 -q --adaptive-threshold 0.2";
  CliResult r = runCli(base + " --adaptive-passes 1 --max-elements 400 --stats " + (dir / "stats.json").string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const nlohmann::json stats = nlohmann::json::parse(readText(dir / "stats.json"));
  const std::int64_t initial = stats["adaptive"]["initial_elements"], added = stats["adaptive"]["pass1"]["added"];
  EXPECT_GT(added, 0);
  EXPECT_EQ(stats["adaptive"]["passes"], 1);
  EXPECT_FALSE(stats["adaptive"].contains("pass2"));
  // Each split element becomes four: three more per split, the forced ones included.
  EXPECT_EQ(added % 3, 0);
  EXPECT_EQ(stats["adaptive"]["pass1"]["elements"], initial + added);
  EXPECT_EQ(stats["mesh"]["elements"], initial + added);
  EXPECT_LE(initial + added, 400);

  // A budget of 10 more elements than the first mesh allows three splits at most.
  CliResult capped = runCli(base + " --adaptive-passes 3 --max-elements " + std::to_string(initial + 10) +
                            " --stats " + (dir / "capped.json").string());
  ASSERT_EQ(capped.exitCode, 0) << capped.output;
  const nlohmann::json cappedStats = nlohmann::json::parse(readText(dir / "capped.json"));
  EXPECT_GT(cappedStats["mesh"]["elements"].get<std::int64_t>(), initial);
  EXPECT_LE(cappedStats["mesh"]["elements"].get<std::int64_t>(), initial + 10);
}

// A warning raised while the solve runs is printed then, not after the
// minutes the rest of the solve takes: the infinite plane is skipped when the
// first mesh is built, before the first adaptive pass reports.
TEST(RadiosityCommand, WarningsArePrintedWhenTheyArise) {
  TempDir dir("radiosity-warn-early");
  std::string scene = readText(sourcePath("scenes/cornell-box.json"));
  const std::string objects = "\"objects\": [";
  ASSERT_NE(scene.find(objects), std::string::npos);
  scene.insert(scene.find(objects) + objects.size(),
               R"({ "type": "plane", "name": "ground", "point": [0, -10, 0], "material": "white" },)");
  std::ofstream(dir / "with-plane.json") << scene;
  CliResult r = runCli("radiosity " + (dir / "with-plane.json").string() +
                       " --hemicube-resolution 32 --max-element-area 20000 -q --adaptive-threshold 0.2 "
                       "--adaptive-passes 1");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const std::string warning = "penumbra: warning: radiosity: plane 'ground' is infinite";
  const std::size_t warned = r.output.find(warning), pass = r.output.find("adaptive pass 1:");
  ASSERT_NE(warned, std::string::npos) << r.output;
  ASSERT_NE(pass, std::string::npos) << r.output;
  EXPECT_LT(warned, pass) << r.output;
  // Printed once: flush() at the end repeats only kinds that came again.
  EXPECT_EQ(r.output.find(warning, warned + 1), std::string::npos) << r.output;
}

TEST(RadiosityCommand, OutputImageShowsTheSolution) {
  TempDir dir("radiosity-image");
  CliResult r = runCli("radiosity " + sourcePath("scenes/cornell-box.json") +
                       " --hemicube-resolution 32 --max-element-area 20000 -q -o " + (dir / "cornell.pfm").string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  Result<Image> image = readImage(dir / "cornell.pfm");
  ASSERT_TRUE(image.ok()) << image.error().message;
  EXPECT_EQ(image->width, 512);  // the scene camera's resolution
  EXPECT_EQ(image->height, 512);
  // The light (L_e = (17, 12, 4)) is seen from below: radiance B/pi = L_e + rho H/pi there, at least L_e.
  float brightest = 0.0f, darkest = 1e30f;
  for (const Rgb& p : image->pixels) {
    brightest = std::max(brightest, p.x);
    darkest = std::min(darkest, std::min({p.x, p.y, p.z}));
  }
  EXPECT_GE(brightest, 17.0f);
  EXPECT_LT(brightest, 17.0f * 1.5f);
  EXPECT_GE(darkest, 0.0f);
}

TEST(RadiosityCommand, TessellationToleranceBoundsTheSpheresArea) {
  TempDir dir("radiosity-tessellation");
  const auto scene = dir / "ball.json";
  std::ofstream(scene) << R"({
    "format": "penumbra/1",
    "camera": { "eye": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 60, "resolution": [16, 16] },
    "materials": { "lamp": { "diffuse": [0.5, 0.5, 0.5], "emission": [1, 1, 1] } },
    "objects": [ { "type": "sphere", "material": "lamp", "center": [0, 0, 0], "radius": 2 } ]
  })";
  constexpr double kPi = 3.14159265358979323846;
  const double exact = 4.0 * kPi * 4.0;
  std::int64_t previous = 0;
  for (const double tolerance : {0.1, 0.01}) {
    const auto patches = dir / "patches.csv";
    CliResult r = runCli("radiosity " + scene.string() + " --hemicube-resolution 16 -q --tessellation-tolerance " +
                         std::to_string(tolerance) + " --patches " + patches.string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    std::istringstream rows(readText(patches));
    std::string line;
    std::getline(rows, line);
    double area = 0.0;
    std::int64_t count = 0;
    while (std::getline(rows, line)) {
      std::istringstream fields(line);
      std::string id, a;
      std::getline(fields, id, ',');
      std::getline(fields, a, ',');
      area += std::stod(a);
      ++count;
    }
    // Inscribed facets within t of a sphere of radius r keep at least 1 - 2t/r of its area.
    EXPECT_LE(area, exact) << tolerance;
    EXPECT_GE(area, exact * (1.0 - 2.0 * tolerance / 2.0)) << tolerance;
    EXPECT_GT(count, previous) << tolerance;
    previous = count;
  }
}

TEST(RadiosityCommand, HierarchicalSolvesWithoutAMatrix) {
  TempDir dir("radiosity-hierarchical");
  const std::string args = "radiosity " + sourcePath("scenes/cornell-box.json") +
                           " --solver hierarchical --max-element-area 20000 -q --report " +
                           (dir / "report.csv").string() + " --patches " + (dir / "patches.csv").string() +
                           " --stats " + (dir / "stats.json").string() + " -o " + (dir / "cornell.png").string();
  CliResult r = runCli(args);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_GT(std::filesystem::file_size(dir / "cornell.png"), 1000u);
  const nlohmann::json stats = nlohmann::json::parse(readText(dir / "stats.json"));
  EXPECT_EQ(stats["solver"]["name"], "hierarchical");
  EXPECT_EQ(stats["solver"]["storage"], "hierarchical");
  EXPECT_EQ(stats["solver"]["converged"], 1);
  EXPECT_GT(stats["hierarchical"]["links"].get<std::int64_t>(), 0);
  const std::int64_t elements = stats["mesh"]["elements"];
  const std::string patches = readText(dir / "patches.csv");
  EXPECT_EQ(std::count(patches.begin(), patches.end(), '\n'), elements + 1);
  // The header and one report row per iteration of every pass.
  const std::string report = readText(dir / "report.csv");
  EXPECT_EQ(std::count(report.begin(), report.end(), '\n'), stats["solver"]["iterations"].get<std::int64_t>() + 1);
  const double emitted = stats["energy"]["emitted"], absorbed = stats["energy"]["absorbed"],
               escaped = stats["energy"]["escaped"];
  EXPECT_NEAR(absorbed + escaped, emitted, 0.01 * emitted);
}

TEST(RadiosityCommand, HierarchicalRefusesTheMatrix) {
  TempDir dir("radiosity-hierarchical-matrix");
  CliResult r = runCli("radiosity " + sourcePath("scenes/cornell-box.json") + " --solver hierarchical --matrix " +
                       (dir / "matrix.csv").string());
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("hierarchical"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--matrix"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "matrix.csv"));
}

TEST(RadiosityCommand, CudaWithoutADeviceIsRefusedClearly) {
  const std::string patches = (std::filesystem::temp_directory_path() / "penumbra-cuda-refused.csv").string();
  std::filesystem::remove(patches);
  CliResult r = runCli("radiosity " + sourcePath("scenes/cornell-box.json") + " --device cuda --patches " + patches);
  if (r.exitCode == 0) GTEST_SKIP() << "a CUDA device is present; tests/cuda checks the GPU solve";
  // One message that names the device and what to do, and no partial output.
  EXPECT_NE(r.output.find("--device cuda"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("CUDA"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(patches));
}

TEST(RadiosityCommand, UnknownSolverIsRefused) {
  CliResult r = runCli("radiosity " + sourcePath("scenes/cornell-box.json") + " --solver conjugate-gradient");
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("--solver"), std::string::npos) << r.output;
}

TEST(RadiosityCommand, PerfectReflectorInClosedBoxIsRefused) {
  TempDir dir("radiosity-furnace");
  const auto scene = dir / "furnace.json";
  std::ofstream(scene) << R"({
    "format": "penumbra/1",
    "camera": { "eye": [0.5, 0.5, 0.5], "look_at": [0.5, 0.5, 0], "up": [0, 1, 0], "fov_y": 60, "resolution": [16, 16] },
    "materials": { "mirrorwhite": { "diffuse": [1, 1, 1] },
                   "lamp": { "diffuse": [1, 1, 1], "emission": [1, 1, 1] } },
    "objects": [
      { "type": "quad", "material": "lamp",        "vertices": [[0,0,0],[1,0,0],[1,1,0],[0,1,0]] },
      { "type": "quad", "material": "mirrorwhite", "vertices": [[0,0,1],[0,1,1],[1,1,1],[1,0,1]] },
      { "type": "quad", "material": "mirrorwhite", "vertices": [[0,0,0],[0,0,1],[1,0,1],[1,0,0]] },
      { "type": "quad", "material": "mirrorwhite", "vertices": [[0,1,0],[1,1,0],[1,1,1],[0,1,1]] },
      { "type": "quad", "material": "mirrorwhite", "vertices": [[0,0,0],[0,1,0],[0,1,1],[0,0,1]] },
      { "type": "quad", "material": "mirrorwhite", "vertices": [[1,0,0],[1,0,1],[1,1,1],[1,1,0]] }
    ]
  })";
  CliResult r = runCli("radiosity " + scene.string() + " --hemicube-resolution 32");
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("no steady state"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

}  // namespace
}  // namespace penumbra::test
