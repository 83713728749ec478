#include "engine/mesh_import.h"

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <string>

namespace penumbra {
namespace {

const std::string kData = PENUMBRA_SOURCE_DIR "/tests/engine/data/";
const std::string kCornellObj = PENUMBRA_MODELS_DIR "/cornell_box.obj";
const SourceLocation kWhere{"scene.json", 7, 13};

double totalArea(const TriangleMesh& m) {
  double area = 0.0;
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    const Vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
               c = m.positions[m.indices[3 * t + 2]];
    area += 0.5 * double(glm::length(glm::cross(b - a, c - a)));
  }
  return area;
}

std::string importError(const std::string& file, const MeshImportOptions& options = {}) {
  Diagnostics d;
  try {
    importMesh(file, kWhere, d, options);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error importing " << file;
  return {};
}

TEST(MeshImport, CornellBoxObjHasEighteenQuads) {
  // 18 quads (3 on the floor, light, ceiling, back, two side walls, 5 + 5 on
  // the blocks; the front wall is commented out), so 36 triangles.
  Diagnostics d;
  const TriangleMesh m = importMesh(kCornellObj, kWhere, d);
  EXPECT_EQ(m.triangleCount(), 36u);
  EXPECT_TRUE(m.faceMaterials.empty());  // no resolver: every face is the instance's
  EXPECT_TRUE(m.normals.empty());
  EXPECT_FALSE(m.smoothShading);
  EXPECT_FLOAT_EQ(m.bounds().upper.x, 556.0f);
  EXPECT_FLOAT_EQ(m.bounds().upper.y, 548.8f);
  EXPECT_FLOAT_EQ(m.bounds().upper.z, 559.2f);
}

TEST(MeshImport, CornellBoxObjMapsUsemtlNamesWithoutItsMtlFile) {
  const std::map<std::string, std::uint32_t> scene = {{"white", 0}, {"red", 1}, {"green", 2}, {"light", 3}};
  MeshImportOptions options;
  options.resolveMaterial = [&](const std::string& name) -> std::optional<std::uint32_t> {
    const auto it = scene.find(name);
    return it == scene.end() ? std::nullopt : std::optional<std::uint32_t>(it->second);
  };
  Diagnostics d;
  const TriangleMesh m = importMesh(kCornellObj, kWhere, d, options);
  ASSERT_EQ(m.faceMaterials.size(), 36u);
  std::map<std::uint32_t, int> perMaterial;
  for (std::uint32_t id : m.faceMaterials) ++perMaterial[id];
  EXPECT_EQ(perMaterial[0], 30);  // floor 3 + ceiling + back wall + 10 block faces, as quads
  EXPECT_EQ(perMaterial[1], 2);
  EXPECT_EQ(perMaterial[2], 2);
  EXPECT_EQ(perMaterial[3], 2);
  EXPECT_EQ(d.count("missing-material-library"), 1u);
  EXPECT_NE(d.summary().front().find("cornell_box.mtl"), std::string::npos);
}

TEST(MeshImport, UnresolvedMaterialsFallBackToTheInstance) {
  MeshImportOptions options;
  options.resolveMaterial = [](const std::string& name) -> std::optional<std::uint32_t> {
    return name == "red" ? std::optional<std::uint32_t>(5) : std::nullopt;
  };
  Diagnostics d;
  const TriangleMesh m = importMesh(kCornellObj, kWhere, d, options);
  ASSERT_EQ(m.faceMaterials.size(), 36u);
  EXPECT_EQ(std::count(m.faceMaterials.begin(), m.faceMaterials.end(), 5u), 2);
  EXPECT_EQ(std::count(m.faceMaterials.begin(), m.faceMaterials.end(), kInstanceMaterial), 34);
}

TEST(MeshImport, AsciiPlyQuadWithNormals) {
  Diagnostics d;
  const TriangleMesh m = importMesh(kData + "quad.ply", kWhere, d);
  EXPECT_EQ(m.triangleCount(), 2u);
  EXPECT_NEAR(totalArea(m), 1.0, 1e-6);
  ASSERT_EQ(m.normals.size(), m.vertexCount());
  for (const Vec3& n : m.normals) EXPECT_EQ(n, Vec3(0, 0, 1));
  EXPECT_TRUE(m.smoothShading);
  // Counter-clockwise seen from +z, as the file lists it.
  const Vec3 a = m.positions[m.indices[0]], b = m.positions[m.indices[1]], c = m.positions[m.indices[2]];
  EXPECT_GT(glm::cross(b - a, c - a).z, 0.0f);
  EXPECT_EQ(d.total(), 0u);
}

TEST(MeshImport, FlatNormalsDropTheFilesNormals) {
  MeshImportOptions options;
  options.normals = MeshNormals::Flat;
  Diagnostics d;
  const TriangleMesh m = importMesh(kData + "quad.ply", kWhere, d, options);
  EXPECT_TRUE(m.normals.empty());
  EXPECT_FALSE(m.smoothShading);
}

TEST(MeshImport, GeneratedNormalsWhenAskedForSmoothShading) {
  MeshImportOptions options;
  options.normals = MeshNormals::Generate;
  Diagnostics d;
  const TriangleMesh m = importMesh(kData + "tetrahedron.obj", kWhere, d, options);
  EXPECT_EQ(m.triangleCount(), 4u);
  ASSERT_EQ(m.normals.size(), m.vertexCount());
  for (const Vec3& n : m.normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
  EXPECT_TRUE(m.smoothShading);
}

TEST(MeshImport, GltfWithEmbeddedBufferAppliesNodeTransform) {
  std::string seen;
  MeshImportOptions options;
  options.resolveMaterial = [&](const std::string& name) -> std::optional<std::uint32_t> {
    seen = name;
    return 2u;
  };
  Diagnostics d;
  const TriangleMesh m = importMesh(kData + "square.gltf", kWhere, d, options);
  EXPECT_EQ(m.triangleCount(), 2u);
  // The unit square of the buffer, moved by the node's translation (1, 2, 3).
  const Bounds3 b = m.bounds();
  EXPECT_EQ(b.lower, Vec3(1, 2, 3));
  EXPECT_EQ(b.upper, Vec3(2, 3, 3));
  EXPECT_EQ(seen, "gltf_red");
  EXPECT_EQ(m.faceMaterials, std::vector<std::uint32_t>(2, 2u));
}

TEST(MeshImport, ZeroAreaTrianglesAreDroppedAndCounted) {
  Diagnostics d;
  const TriangleMesh m = importMesh(kData + "degenerate.ply", kWhere, d);
  EXPECT_EQ(m.triangleCount(), 2u);
  EXPECT_NEAR(totalArea(m), 1.0, 1e-6);
  EXPECT_EQ(d.count("zero-area-triangles"), 1u);
  EXPECT_NE(d.summary().front().find("dropped 2 zero-area triangles from"), std::string::npos) << d.summary().front();
  EXPECT_NE(d.summary().front().find("degenerate.ply"), std::string::npos);
}

TEST(MeshImport, OutOfRangeIndexNamesFileAndFace) {
  const std::string m = importError(kData + "bad_index.ply");
  EXPECT_NE(m.find("scene.json:7:13"), std::string::npos) << m;
  EXPECT_NE(m.find("bad_index.ply"), std::string::npos) << m;
  EXPECT_NE(m.find("face 1"), std::string::npos) << m;
  EXPECT_NE(m.find("vertex 7"), std::string::npos) << m;
}

// assimp's glTF importer drops a face whose index is past the vertices and
// says so only to its logger; the file is refused instead of losing a face.
TEST(MeshImport, GltfFaceDroppedByTheImporterIsAnError) {
  const std::string m = importError(kData + "bad_index.gltf");
  EXPECT_NE(m.find("scene.json:7:13"), std::string::npos) << m;
  EXPECT_NE(m.find("bad_index.gltf"), std::string::npos) << m;
  EXPECT_NE(m.find("out-of-range indices"), std::string::npos) << m;
  // The importer's logger is ours only during the import.
  EXPECT_EQ(importMesh(kData + "square.gltf", kWhere, *std::make_unique<Diagnostics>()).triangleCount(), 2u);
}

TEST(MeshImport, DeviceIsRefusedBeforeReading) {
  const std::string m = importError("/dev/zero");
  EXPECT_NE(m.find("character device"), std::string::npos) << m;
}

TEST(MeshImport, NonFiniteVertexNamesFileAndVertex) {
  const std::string m = importError(kData + "nan_vertex.ply");
  EXPECT_NE(m.find("nan_vertex.ply"), std::string::npos) << m;
  EXPECT_NE(m.find("vertex 2"), std::string::npos) << m;
  EXPECT_NE(m.find("non-finite"), std::string::npos) << m;
}

TEST(MeshImport, MissingFileNamesThePath) {
  const std::string m = importError(kData + "no_such_mesh.ply");
  EXPECT_NE(m.find("not found"), std::string::npos) << m;
  EXPECT_NE(m.find(kData + "no_such_mesh.ply"), std::string::npos) << m;
}

TEST(MeshImport, UnterminatedPlyHeaderIsRefused) {
  // assimp itself would never return from this file.
  const std::string m = importError(kData + "not_a_mesh.ply");
  EXPECT_NE(m.find("not_a_mesh.ply"), std::string::npos) << m;
  EXPECT_NE(m.find("end_header"), std::string::npos) << m;
}

TEST(MeshImport, FileOfNoKnownFormat) {
  const std::string m = importError(kData + "not_a_mesh.xyz");
  EXPECT_NE(m.find("not_a_mesh.xyz"), std::string::npos) << m;
  EXPECT_NE(m.find("could not be imported"), std::string::npos) << m;
}

TEST(MeshImport, DisplayNameIsUsedInMessages) {
  MeshImportOptions options;
  options.displayName = "models/broken.ply";
  const std::string m = importError(kData + "bad_index.ply", options);
  EXPECT_NE(m.find("mesh file models/broken.ply"), std::string::npos) << m;
}

}  // namespace
}  // namespace penumbra
