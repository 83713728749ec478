// Elements partly inside solids: the open fraction of each element, the rows
// restricted to it, and the furnace that shows why (radiosity/open_area.h).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>

#include "radiosity/open_area.h"
#include "radiosity/pipeline.h"
#include "radiosity/visibility_ray.h"
#include "raytrace/embree_scene.h"

namespace penumbra {
namespace {

/// The quad centred on c spanned by +-u and +-v, its front along cross(u, v).
Polygon quad(const Vec3& c, const Vec3& u, const Vec3& v, MaterialId material, const char* name) {
  return {{c - u - v, c + u - v, c + u + v, c - u + v}, material, name};
}

/// A closed box [-2, 2]^3 whose walls face inwards, and on its floor (y = -2) a
/// block [-0.75, 0.75] x [-2, -1] x [-0.75, 0.75] of five outward faces (no
/// bottom, as the Cornell box's blocks). Every surface emits L_e = 1 and
/// reflects rho = 0.5. With elements of edge 1 the floor's four middle
/// elements lie 0.75 x 0.75 = 56% under the block.
Scene furnaceWithABlock() {
  Scene scene;
  Material glow;
  glow.diffuse = Rgb(0.5f);
  glow.emission = Rgb(1.0f);
  const MaterialId id = scene.addMaterial("glow", glow);
  const Vec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  scene.polygons.push_back(quad(Vec3(0, -2, 0), 2.0f * z, 2.0f * x, id, "floor"));    // faces +y
  scene.polygons.push_back(quad(Vec3(0, 2, 0), 2.0f * x, 2.0f * z, id, "ceiling"));   // faces -y
  scene.polygons.push_back(quad(Vec3(-2, 0, 0), 2.0f * y, 2.0f * z, id, "left"));     // faces +x
  scene.polygons.push_back(quad(Vec3(2, 0, 0), 2.0f * z, 2.0f * y, id, "right"));     // faces -x
  scene.polygons.push_back(quad(Vec3(0, 0, -2), 2.0f * x, 2.0f * y, id, "back"));     // faces +z
  scene.polygons.push_back(quad(Vec3(0, 0, 2), 2.0f * y, 2.0f * x, id, "front"));     // faces -z
  scene.polygons.push_back(quad(Vec3(0, -1, 0), 0.75f * z, 0.75f * x, id, "top"));    // faces +y
  scene.polygons.push_back(quad(Vec3(0.75f, -1.5f, 0), 0.5f * y, 0.75f * z, id, "+x"));
  scene.polygons.push_back(quad(Vec3(-0.75f, -1.5f, 0), 0.75f * z, 0.5f * y, id, "-x"));
  scene.polygons.push_back(quad(Vec3(0, -1.5f, 0.75f), 0.75f * x, 0.5f * y, id, "+z"));
  scene.polygons.push_back(quad(Vec3(0, -1.5f, -0.75f), 0.5f * y, 0.75f * x, id, "-z"));
  for (std::size_t k = 0; k < scene.polygons.size(); ++k) {
    // The walls face the box's centre, the block's faces away from the block's.
    const Polygon& p = scene.polygons[k];
    const Vec3 centre = 0.25f * (p.vertices[0] + p.vertices[1] + p.vertices[2] + p.vertices[3]);
    const float towards = glm::dot(p.normal(), (k < 6 ? Vec3(0.0f) : Vec3(0, -1.5f, 0)) - centre);
    EXPECT_TRUE(k < 6 ? towards > 0.0f : towards < 0.0f) << p.name;
  }
  scene.radiosity.maxElementEdge = 1.0;
  return scene;
}

TEST(OpenArea, FurnaceWithABlockHasTheFurnaceRadiosityOnEveryElement) {
  const Scene scene = furnaceWithABlock();
  RadiosityOptions o;
  o.settings = scene.radiosity;
  o.settings.formFactors = FormFactorKind::Analytic;
  o.settings.solver = SolverKind::GaussSeidel;
  o.settings.tolerance = 1e-9;
  o.settings.maxIterations = 10000;
  Diagnostics diagnostics;
  Result<RadiosityResult> r = solveRadiosity(scene, o, diagnostics);
  ASSERT_TRUE(r.ok()) << r.error().message;
  // Every open point of the enclosure (walls, the floor around the block, the
  // block's faces) sees only open surface of the same B, so B = E / (1 - rho)
  // = 2 pi there. The floor's middle elements hold the radiosity of their
  // open 44%; without the restriction to it they gathered over their whole
  // area (B = pi (1 + 0.44) = 1.44 pi, 28% low) and dimmed their neighbours.
  const double furnace = 2.0 * kPi;
  double largest = 0.0;
  for (std::size_t i = 0; i < r->mesh.size(); ++i) {
    const double error = std::abs(r->solution.radiosity[i].x / furnace - 1.0);
    largest = std::max(largest, error);
    EXPECT_NEAR(r->solution.radiosity[i].x, furnace, 0.01 * furnace) << "element " << i;
  }
  std::printf("  %zu elements, largest |B / 2 pi - 1| %.4f\n", r->mesh.size(), largest);
  // Six walls of 16 and the block's 2.25 + 4 x 1.5, less the footprint's 2.25 of floor.
  EXPECT_NEAR(r->stats.number("mesh.open_area_fraction"), (96.0 + 8.25 - 2.25) / (96.0 + 8.25), 0.005);
}

TEST(OpenArea, OpenFractionsAreTheSharesOutsideTheBlock) {
  const Scene scene = furnaceWithABlock();
  Diagnostics diagnostics;
  const RadiosityMesh mesh = buildRadiosityMesh(scene, MeshingLimits::from(scene.radiosity), diagnostics);
  Result<std::unique_ptr<EmbreeScene>> embree = EmbreeScene::build(scene);
  ASSERT_TRUE(embree.ok());
  std::atomic<std::size_t> counted{0};
  const std::vector<double> open = openFractions(mesh, *embree.value(), visibilityMargin(scene), 1,
                                                 [&counted](std::size_t done) { counted += done; });
  ASSERT_EQ(open.size(), mesh.size());
  EXPECT_EQ(counted.load(), mesh.size());  // what a progress bar over the elements is advanced by
  int partly = 0;
  for (std::size_t i = 0; i < mesh.size(); ++i) {
    const Element& e = mesh.elements[i];
    // Floor elements touching the footprint's square have 1 - 0.75^2 of their area open; all others all of it.
    const bool underBlock = e.centroid.y < -1.99 && std::abs(e.centroid.x) < 1.0 && std::abs(e.centroid.z) < 1.0;
    if (underBlock) {
      ++partly;
      // The footprint's edges fall on the 8 x 8 strata's borders (a quarter in from the element's edges), so
      // every stratum lies wholly in or out and the estimate is exact.
      EXPECT_NEAR(open[i], 1.0 - 0.75 * 0.75, 1e-12) << i;
    } else {
      EXPECT_EQ(open[i], 1.0) << i;
    }
  }
  EXPECT_EQ(partly, 4);
}

TEST(OpenArea, RowsAreDividedByTheOpenFractionUpToASumOfOne) {
  std::vector<float> row = {0.1f, 0.2f, 0.0f, 0.1f};
  EXPECT_DOUBLE_EQ(restrictRowToOpenArea(row, 0.5), 0.5);  // sum 0.4 -> 0.8
  EXPECT_FLOAT_EQ(row[0], 0.2f);
  EXPECT_FLOAT_EQ(row[1], 0.4f);
  EXPECT_FLOAT_EQ(row[3], 0.2f);
  row = {0.3f, 0.3f};
  EXPECT_NEAR(restrictRowToOpenArea(row, 0.5), 0.6, 1e-7);  // 1.2 would exceed 1: divided by the sum
  EXPECT_FLOAT_EQ(row[0] + row[1], 1.0f);
  row = {0.6f, 0.5f};
  EXPECT_DOUBLE_EQ(restrictRowToOpenArea(row, 0.5), 1.0);  // already above 1 (quadrature): left as it is
  EXPECT_FLOAT_EQ(row[0], 0.6f);
  row = {0.3f, 0.3f};
  EXPECT_DOUBLE_EQ(restrictRowToOpenArea(row, 0.0), 0.0);  // wholly buried: receives nothing
  EXPECT_EQ(row[0] + row[1], 0.0f);
  row = {0.3f, 0.3f};
  EXPECT_DOUBLE_EQ(restrictRowToOpenArea(row, 1.0), 1.0);
  EXPECT_FLOAT_EQ(row[0], 0.3f);
}

TEST(OpenArea, DenseRestrictionKeepsTheTransfersReciprocal) {
  // Two elements: A = (2, 1), F_01 = 0.1, F_10 = 0.2 (A_0 F_01 = A_1 F_10 = 0.2), element 0 half open.
  FormFactorMatrix f(2);
  f(0, 1) = 0.1f;
  f(1, 0) = 0.2f;
  std::vector<double> area = {2.0, 1.0};
  const std::vector<double> open = {0.5, 1.0};
  restrictToOpenArea(f, open, area);
  EXPECT_DOUBLE_EQ(area[0], 1.0);
  EXPECT_FLOAT_EQ(f(0, 1), 0.2f);
  EXPECT_DOUBLE_EQ(area[0] * f(0, 1), area[1] * f(1, 0));
}

}  // namespace
}  // namespace penumbra
