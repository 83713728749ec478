// End-to-end: `penumbra radiosity` solves the shipped Cornell box and writes
// the files of the contract; impossible requests end with one clear message.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/cli_runner.h"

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

TEST(RadiosityCommand, CudaIsRefusedClearly) {
  CliResult r = runCli("radiosity " + sourcePath("scenes/cornell-box.json") + " --device cuda");
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("not part of this build yet"), std::string::npos) << r.output;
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
