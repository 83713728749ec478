// The installed package's checks: the Cornell box rendered into memory looks
// like the Cornell box, and its radiosity solution balances its power.
#include <penumbra/penumbra.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

namespace {

int failures = 0;
void check(bool ok, const std::string& what) {
  std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
  if (!ok) ++failures;
}

struct Mean {
  double r = 0, g = 0, b = 0;
};
// The mean colour over columns [x0, x1) of the middle third of the rows.
Mean columns(const penumbra::api::Image& im, int x0, int x1) {
  Mean m;
  int n = 0;
  for (int y = im.height / 3; y < 2 * im.height / 3; ++y)
    for (int x = x0; x < x1; ++x, ++n) {
      const float* p = &im.rgb[3 * (std::size_t(y) * im.width + x)];
      m.r += p[0], m.g += p[1], m.b += p[2];
    }
  m.r /= n, m.g /= n, m.b /= n;
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: package_check CORNELL_BOX_JSON\n");
    return 2;
  }
  check(std::strcmp(penumbra::api::version(), PENUMBRA_API_VERSION) == 0,
        std::string("runtime version ") + penumbra::api::version() + " is the header's " + PENUMBRA_API_VERSION);

  auto scene = penumbra::api::Scene::load(argv[1], {"camera.resolution=[64,64]", "render.integrator=path"});
  check(scene.ok(), "the Cornell box loads: " + scene.message());
  if (!scene) return 1;

  penumbra::api::RenderOptions options;
  options.spp = 16;
  int progressCalls = 0;
  double lastFraction = 0;
  options.progress = [&](double f) {  // one render thread is enough to count without a lock
    ++progressCalls;
    lastFraction = f;
  };
  options.threads = 1;
  auto image = penumbra::api::render(scene.value(), options);
  check(image.ok(), "it renders: " + image.message());
  if (!image) return 1;
  check(image->width == 64 && image->height == 64 && image->rgb.size() == 64 * 64 * 3, "a 64 x 64 RGB image");
  check(!image->partial && progressCalls > 0 && lastFraction == 1.0, "complete, with progress reported up to 1");

  std::size_t brightest = 0;
  for (std::size_t i = 0; i < image->rgb.size() / 3; ++i) {
    const float* p = &image->rgb[3 * i];
    const float* q = &image->rgb[3 * brightest];
    if (p[0] + p[1] + p[2] > q[0] + q[1] + q[2]) brightest = i;
  }
  const int bx = int(brightest % 64), by = int(brightest / 64);
  check(by < 64 / 5 && bx > 20 && bx < 44,
        "the brightest pixel (" + std::to_string(bx) + ", " + std::to_string(by) + ") is the light, at the top centre");
  const Mean left = columns(image.value(), 1, 6), right = columns(image.value(), 58, 63);
  check(left.r > 2 * left.g && left.r > 2 * left.b, "the left wall is red");
  check(right.g > 1.5 * right.r && right.g > 1.5 * right.b, "the right wall is green");

  // One scene rendered from two threads at once gives each the serial image.
  penumbra::api::RenderOptions quick;
  quick.spp = 4;
  auto serial = penumbra::api::render(scene.value(), quick);
  penumbra::api::Result<penumbra::api::Image> a = penumbra::api::Status::error("not run"), b = a;
  std::thread ta([&] { a = penumbra::api::render(scene.value(), quick); });
  std::thread tb([&] { b = penumbra::api::render(scene.value(), quick); });
  ta.join();
  tb.join();
  check(serial.ok() && a.ok() && b.ok() && a->rgb == serial->rgb && b->rgb == serial->rgb,
        "two threads rendering one scene each get the serial image");

  penumbra::api::RenderOptions cancelled;
  cancelled.cancel.emplace();
  cancelled.cancel->cancel();
  auto partial = penumbra::api::render(scene.value(), cancelled);
  check(partial.ok() && partial->partial, "a render cancelled before it starts returns a partial image");

  penumbra::api::RadiosityOptions solve;
  solve.maxElementArea = 10000;
  // Analytic form factors solved to 1e-9 balance to 1e-3; the hemicube's F is
  // reciprocal only to its pixels' error, about 1% here.
  solve.formFactors = "analytic";
  solve.tolerance = 1e-9;
  solve.maxIterations = 10000;
  solve.keepFormFactors = true;
  auto solved = penumbra::api::solveRadiosity(scene.value(), solve);
  check(solved.ok(), "its radiosity solves: " + solved.message());
  if (!solved) return 1;
  check(solved->converged && !solved->history.empty() && solved->history.back().residual <= 1e-9, "converged, with a residual history");
  check(solved->centres.size() == 3 * solved->size() && solved->radiosity.size() == 3 * solved->size(),
        std::to_string(solved->size()) + " elements, three numbers each");
  for (int c = 0; c < 3; ++c) {
    const double emitted = solved->emitted[c], out = solved->absorbed[c] + solved->escaped[c];
    check(emitted > 0 && std::abs(out - emitted) <= 1e-3 * emitted,
          "channel " + std::to_string(c) + ": emitted " + std::to_string(emitted) + " = absorbed + escaped " +
              std::to_string(out));
  }
  auto row = solved->formFactorRow(0);
  double sum = 0;
  if (row) for (double f : row.value()) sum += f;
  check(row.ok() && sum > 0.5 && sum < 1.0 + 1e-3, "row 0 of F sums to " + std::to_string(sum) + " (the box is open at the front: < 1)");
  check(!solved->formFactorRow(solved->size()).ok(), "a row past the end is an error, not a crash");

  auto bad = penumbra::api::Scene::parse("{\"format\": \"penumbra/1\", \"objects\": [{\"type\": \"sphere\"}]}", "bad.json");
  check(!bad.ok() && bad.message().find("bad.json:") == 0, "a bad scene is an error naming the file: " + bad.message());
  return failures == 0 ? 0 : 1;
}
