// Solve a scene's radiosity and print the power balance and the residuals.
#include <penumbra/penumbra.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  auto scene = penumbra::api::Scene::load(argv[1]);
  if (!scene) {
    std::fprintf(stderr, "%s\n", scene.message().c_str());
    return 1;
  }
  penumbra::api::RadiosityOptions options;
  options.maxElementArea = 10000;  // coarser than the scene's, for a quick solve
  options.keepFormFactors = true;  // for the balance and formFactorRow
  options.progress = [](int iteration, double residual) {
    if (iteration % 10 == 0) std::printf("  iteration %d: residual %.3g\n", iteration, residual);
  };
  auto solved = penumbra::api::solveRadiosity(scene.value(), options);
  if (!solved) {
    std::fprintf(stderr, "%s\n", solved.message().c_str());
    return 1;
  }
  std::printf("%zu elements, %d iterations, residual %.3g\n", solved->size(), solved->iterations, solved->residual);
  std::printf("emitted %.6g = absorbed %.6g + escaped %.6g (red)\n", solved->emitted[0], solved->absorbed[0],
              solved->escaped[0]);
  auto row = solved->formFactorRow(0);
  double sum = 0;
  for (double f : row.value()) sum += f;
  std::printf("sum of F_0j: %.4f\n", sum);
  return 0;
}
