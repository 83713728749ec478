// The whole solve on the Cornell box: power balance, the CSV contracts, and
// the memory guard with its on-demand fallback.
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>

#include "engine/progress.h"
#include "engine/scene_loader.h"
#include "radiosity/pipeline.h"

namespace penumbra {
namespace {

Scene cornellBox() {
  Diagnostics diagnostics;
  Result<Scene> scene = loadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell-box.json", diagnostics);
  EXPECT_TRUE(scene.ok()) << scene.error().message;
  return std::move(scene.value());
}

/// The Cornell box with its open front (z = 0) closed by a black, non-emitting
/// window facing inwards: what reaches the window is what escapes.
Scene cornellBoxWithWindow() {
  Scene scene = cornellBox();
  const MaterialId black = scene.addMaterial("window", Material{});
  scene.polygons.push_back({{{0, 0, 0}, {556, 0, 0}, {556, 548.8f, 0}, {0, 548.8f, 0}}, black, "window"});
  return scene;
}

RadiosityOptions coarse(FormFactorKind method, SolverKind solver) {
  RadiosityOptions o;
  o.settings.maxElementArea = 10000;
  o.settings.formFactors = method;
  o.settings.solver = solver;
  o.settings.tolerance = 1e-9;
  o.settings.maxIterations = 10000;
  o.keepMatrix = true;
  return o;
}

double sum(const DVec3& v) { return v.x + v.y + v.z; }

TEST(Pipeline, CornellBoxEnergyBalance) {
  const Scene scene = cornellBox();
  Diagnostics diagnostics;
  Result<RadiosityResult> r = solveRadiosity(scene, coarse(FormFactorKind::Analytic, SolverKind::GaussSeidel), diagnostics);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_TRUE(r->solution.converged);
  const EnergyBalance e = energyBalance(r->system, *r->formFactors, r->solution.radiosity);
  const double emitted = sum(e.emitted);
  // The light: 130 x 105 with E = pi * (17 + 12 + 4).
  EXPECT_NEAR(emitted, 130.0 * 105.0 * kPi * 33.0, 1e-6 * emitted);
  const double imbalance = std::abs(emitted - sum(e.absorbed) - sum(e.escaped)) / emitted;
  std::printf("  emitted %.6g absorbed %.6g escaped %.6g, imbalance %.2e, reciprocity error %.2e\n", emitted,
              sum(e.absorbed), sum(e.escaped), imbalance, r->checks->reciprocityError);
  // emitted - absorbed - escaped = sum A B - sum A F B: zero up to the residual
  // and to F's reciprocity (analytic: quadrature error).
  EXPECT_LT(imbalance, 1e-3);
  EXPECT_GT(sum(e.escaped), 0.05 * emitted);  // the open front lets a good share out
  EXPECT_EQ(r->checks->negative + r->checks->notFinite, 0u);
  EXPECT_LE(r->checks->maxRowSum, 1.0 + 1e-3);
}

/// The open Cornell box against the same box closed by a black window.
struct EscapeThroughTheFront {
  double emitted = 0.0, throughFront = 0.0, escapedOpen = 0.0, backOfLight = 0.0, walls = 0.0;
};

EscapeThroughTheFront escapeThroughTheFront(bool restrictToOpenArea) {
  Diagnostics diagnostics;
  RadiosityOptions options = coarse(FormFactorKind::Analytic, SolverKind::Jacobi);
  options.restrictToOpenArea = restrictToOpenArea;
  Result<RadiosityResult> a = solveRadiosity(cornellBox(), options, diagnostics);
  Result<RadiosityResult> b = solveRadiosity(cornellBoxWithWindow(), options, diagnostics);
  EXPECT_TRUE(a.ok() && b.ok());
  if (!a.ok() || !b.ok()) return {};
  const EnergyBalance open_ = energyBalance(a->system, *a->formFactors, a->solution.radiosity);
  const EnergyBalance closed_ = energyBalance(b->system, *b->formFactors, b->solution.radiosity);
  // The window absorbs all it receives, so its absorbed power is the power through the front.
  const Patch& window = b->mesh.patches.back();
  DVec3 throughFront(0.0);
  const FormFactorMatrix& f = *b->formFactors;
  for (std::size_t i = 0; i < b->mesh.size(); ++i)
    for (std::uint32_t j = window.firstElement; j < window.firstElement + window.elementCount; ++j)
      throughFront += b->system.area[i] * b->solution.radiosity[i] * double(f(i, j));
  EscapeThroughTheFront e;
  e.emitted = sum(closed_.emitted);
  e.throughFront = sum(throughFront);
  e.escapedOpen = sum(open_.escaped);
  e.backOfLight = sum(closed_.escaped);
  e.walls = sum(closed_.absorbed) - e.throughFront;  // the window absorbs all it receives
  std::printf("  open-area restriction %s: through the front %.6g, escaped in the open box %.6g, left over when "
              "closed %.3g\n", restrictToOpenArea ? "on" : "off", e.throughFront, e.escapedOpen, e.backOfLight);
  return e;
}

TEST(Pipeline, CornellBoxEscapeThroughTheFront) {
  // The plain constant-element system. Emitted = absorbed by the walls +
  // through the front (what the window absorbs) + what falls on the back of
  // the light, which hangs 0.1 below the ceiling: one-sided patches have no
  // back to receive it; the elements straddling the light's rim and the
  // blocks' footprints leak ~1% of the power there (radiosity/open_area.h).
  const EscapeThroughTheFront plain = escapeThroughTheFront(false);
  EXPECT_NEAR(plain.walls + plain.throughFront + plain.backOfLight, plain.emitted, 1e-6 * plain.emitted);
  EXPECT_GT(plain.throughFront, 0.25 * plain.emitted);
  EXPECT_GT(plain.backOfLight, 0.0);
  EXPECT_LT(plain.backOfLight, 0.02 * plain.emitted);
  // The window adds a black receiver and changes no other radiosity, so what
  // the open box loses is what the window catches plus the light's back.
  EXPECT_NEAR(plain.escapedOpen, plain.throughFront + plain.backOfLight, 1e-6 * plain.emitted);

  // Solving for the open part of those elements: the balance still holds
  // exactly, and the leak is down to a trace (only the 0.1 slit round the
  // light's rim lets light behind it).
  const EscapeThroughTheFront open = escapeThroughTheFront(true);
  EXPECT_NEAR(open.walls + open.throughFront + open.backOfLight, open.emitted, 1e-6 * open.emitted);
  EXPECT_GT(open.throughFront, 0.25 * open.emitted);
  EXPECT_LT(std::abs(open.backOfLight), 1e-3 * open.emitted);
  // The window identity holds only up to the partly buried elements whose
  // rows the window lifts to the cap of a sum of 1 (restrictRowToOpenArea):
  // measured 3.9e-4 of the emitted power at 236 elements.
  EXPECT_NEAR(open.escapedOpen, open.throughFront + open.backOfLight, 1e-3 * open.emitted);
}

TEST(Pipeline, CsvHeadersFollowTheContract) {
  const Scene scene = cornellBox();
  Diagnostics diagnostics;
  RadiosityOptions o = coarse(FormFactorKind::Hemicube, SolverKind::Southwell);
  o.settings.hemicubeResolution = 32;
  o.settings.tolerance = 1e-3;
  Result<RadiosityResult> r = solveRadiosity(scene, o, diagnostics);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const std::string patches = patchesCsv(r->mesh, r->system, r->solution.radiosity);
  EXPECT_EQ(patches.substr(0, patches.find('\n')),
            "id,area,cx,cy,cz,nx,ny,nz,rho_r,rho_g,rho_b,e_r,e_g,e_b,b_r,b_g,b_b,patch");
  EXPECT_EQ(std::count(patches.begin(), patches.end(), '\n'), std::ptrdiff_t(r->mesh.size() + 1));
  EXPECT_EQ(patches.find("\n0,"), patches.find('\n'));  // ids from 0
  const std::string matrix = matrixCsv(*r->formFactors);
  EXPECT_EQ(matrix.substr(0, 6), "i,j,f\n");
  const std::string report = reportCsv(r->solution);
  EXPECT_EQ(report.substr(0, report.find('\n')), "iteration,residual,unshot,seconds");
  EXPECT_EQ(std::count(report.begin(), report.end(), '\n'), std::ptrdiff_t(r->solution.reports.size() + 1));
  // The light's elements: E = pi * L_e = pi * (17, 12, 4).
  std::istringstream rows(patches);
  std::string line;
  std::getline(rows, line);
  bool sawLight = false;
  while (std::getline(rows, line)) {
    double values[18];
    char comma;
    std::istringstream fields(line);
    for (int k = 0; k < 18; ++k) fields >> values[k] >> comma;
    if (values[11] > 0) {
      sawLight = true;
      EXPECT_NEAR(values[11], kPi * 17, 1e-4);
      EXPECT_NEAR(values[13], kPi * 4, 1e-4);
      EXPECT_GE(values[14], values[11]);  // B >= E
    }
  }
  EXPECT_TRUE(sawLight);
}

TEST(Pipeline, DenseMatrixTooLargeIsRefusedOrSolvedOnDemand) {
  const Scene scene = cornellBox();
  Diagnostics diagnostics;
  RadiosityOptions o = coarse(FormFactorKind::Hemicube, SolverKind::Jacobi);
  o.settings.hemicubeResolution = 32;
  o.settings.tolerance = 1e-3;
  o.keepMatrix = false;
  o.availableBytes = 1000.0;
  Result<RadiosityResult> refused = solveRadiosity(scene, o, diagnostics);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("southwell"), std::string::npos) << refused.error().message;
  o.settings.solver = SolverKind::Southwell;
  Result<RadiosityResult> onDemand = solveRadiosity(scene, o, diagnostics);
  ASSERT_TRUE(onDemand.ok()) << onDemand.error().message;
  EXPECT_TRUE(onDemand->solution.converged);
  EXPECT_TRUE(onDemand->solution.residualIsBound);
  EXPECT_FALSE(onDemand->formFactors.has_value());
  // The rows it computed were checked as they came.
  EXPECT_GT(onDemand->stats.number("form_factors.rows_computed"), 0.0);
  EXPECT_EQ(onDemand->stats.number("form_factors.negative", -1.0), 0.0);
  EXPECT_EQ(onDemand->stats.number("form_factors.not_finite", -1.0), 0.0);
  EXPECT_LE(onDemand->stats.number("form_factors.max_row_sum", 2.0), 1.0 + 1e-6);
  // Hierarchical radiosity forms no F: the memory check does not apply to it.
  o.settings.solver = SolverKind::Hierarchical;
  o.settings.maxElementArea = 20000;
  Result<RadiosityResult> hierarchical = solveRadiosity(scene, o, diagnostics);
  ASSERT_TRUE(hierarchical.ok()) << hierarchical.error().message;
  EXPECT_TRUE(hierarchical->solution.converged);
  EXPECT_FALSE(hierarchical->formFactors.has_value());
}

// Progress wraps the solver's callback to feed the status line: the
// caller's own callback must still hear of every iteration, on the dense
// path and on the rows-on-demand one, and nothing is drawn off a terminal.
TEST(Pipeline, ShowProgressKeepsTheCallersIterationReportsAndDrawsNothingOffATerminal) {
  if (Progress::stderrIsTerminal()) GTEST_SKIP() << "stderr is a terminal here";
  const Scene scene = cornellBox();
  for (const bool onDemand : {false, true}) {
    Diagnostics diagnostics;
    RadiosityOptions o = coarse(FormFactorKind::Hemicube, onDemand ? SolverKind::Southwell : SolverKind::Jacobi);
    o.settings.hemicubeResolution = 32;
    o.settings.tolerance = 1e-6;
    o.keepMatrix = false;
    if (onDemand) o.availableBytes = 1000.0;
    o.showProgress = true;
    std::vector<int> heard;
    o.onIteration = [&heard](const IterationReport& report) { heard.push_back(report.iteration); };
    testing::internal::CaptureStderr();
    Result<RadiosityResult> r = solveRadiosity(scene, o, diagnostics);
    const std::string written = testing::internal::GetCapturedStderr();
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r->solution.residualIsBound, onDemand);
    EXPECT_EQ(written.find('\r'), std::string::npos) << "a progress line was drawn: " << written;
    ASSERT_EQ(heard.size(), r->solution.reports.size()) << (onDemand ? "on demand" : "dense");
    for (std::size_t k = 0; k < heard.size(); ++k) EXPECT_EQ(heard[k], r->solution.reports[k].iteration);
    EXPECT_EQ(heard.back(), r->solution.iterations);
  }
}

}  // namespace
}  // namespace penumbra
