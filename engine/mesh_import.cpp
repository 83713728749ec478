// Why assimp: one library and one API cover every format we promise (OBJ
// with MTL, ASCII and binary PLY, glTF 2 as .gltf and .glb) and many more
// (FBX, DAE, STL, 3DS) at no extra cost; its scene graph gives node
// transforms uniformly; and its ValidateDataStructure step rejects broken
// files before we read them. Single-format parsers (tinyobjloader, happly,
// cgltf) would each need their own glue and their own validation. We still
// check indices and vertex values ourselves below: validation is the one
// thing a renderer cannot afford to take on trust.
#include "engine/mesh_import.h"

#include <fmt/format.h>

#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>
#include <assimp/LogStream.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <fstream>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "engine/input_file.h"
#include "engine/ply_header.h"
#include "engine/polygon_triangulate.h"
#include "engine/transform.h"

namespace penumbra {
namespace {

Mat4 toGlm(const aiMatrix4x4& m) {
  Mat4 out;
  for (unsigned row = 0; row < 4; ++row)
    for (unsigned col = 0; col < 4; ++col) out[int(col)][int(row)] = m[row][col];  // assimp is row-major
  return out;
}

std::string lowerExtension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// assimp carries on silently when an OBJ's material library is missing; say
// so, because the colours then come from the scene's materials of the same
// names, or from the object's material.
void warnAboutMissingMaterialLibraries(const std::filesystem::path& file, const std::string& name,
                                       Diagnostics& diagnostics) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t start = line.find_first_not_of(" \t");
    if (start == std::string::npos || line.compare(start, 6, "mtllib") != 0) continue;
    std::string library = line.substr(start + 6);
    library.erase(0, library.find_first_not_of(" \t"));
    library.erase(library.find_last_not_of(" \t\r") + 1);
    if (library.empty()) continue;
    if (!std::filesystem::exists(file.parent_path() / library))
      diagnostics.warn("missing-material-library",
                       fmt::format("{} names material library {}, which does not exist; its usemtl names are "
                                   "matched against the scene's materials, and faces without a match use the "
                                   "object's material",
                                   name, library));
  }
}

std::string partLabel(const aiScene& scene, const aiMesh& m) {
  if (scene.mNumMeshes <= 1) return {};
  return m.mName.length > 0 ? fmt::format(" of its part \"{}\"", m.mName.C_Str()) : std::string(" of one part");
}

// Runs on the scene as read, before any post-processing step: a NaN
// compares unequal to everything and would be welded to a neighbour, and
// triangulation would read through a bad index.
void validate(const aiScene& scene, const std::string& name, const SourceLocation& where) {
  for (unsigned i = 0; i < scene.mNumMeshes; ++i) {
    const aiMesh& m = *scene.mMeshes[i];
    for (unsigned v = 0; v < m.mNumVertices; ++v) {
      const Vec3 p(m.mVertices[v].x, m.mVertices[v].y, m.mVertices[v].z);
      if (!isFinite(p))
        throw InputError(where, fmt::format("mesh file {}: vertex {}{} has a non-finite coordinate ({}, {}, {})",
                                            name, v, partLabel(scene, m), p.x, p.y, p.z),
                         "every coordinate must be a finite number");
    }
    for (unsigned f = 0; f < m.mNumFaces; ++f)
      for (unsigned k = 0; k < m.mFaces[f].mNumIndices; ++k)
        if (m.mFaces[f].mIndices[k] >= m.mNumVertices)
          throw InputError(where, fmt::format("mesh file {}: face {}{} refers to vertex {}, but there are only {} "
                                              "vertices",
                                              name, f, partLabel(scene, m), m.mFaces[f].mIndices[k], m.mNumVertices),
                           "indices count from 0 and must be below the vertex count");
  }
}

class MeshMerger {
 public:
  MeshMerger(const aiScene& scene, const std::string& name, const SourceLocation& where,
             const MeshImportOptions& options)
      : scene_(scene), name_(name), where_(where), options_(options) {}

  void addNode(const aiNode& node, const Mat4& parentFromNode) {
    const Mat4 worldFromNode = parentFromNode * toGlm(node.mTransformation);
    for (unsigned i = 0; i < node.mNumMeshes; ++i) addMesh(*scene_.mMeshes[node.mMeshes[i]], worldFromNode);
    for (unsigned i = 0; i < node.mNumChildren; ++i) addNode(*node.mChildren[i], worldFromNode);
  }

  TriangleMesh finish(Diagnostics& diagnostics) {
    if (skippedPrimitives_ > 0)
      diagnostics.warn("mesh-points-lines", fmt::format("ignored {} point and line primitives in {}; only "
                                                        "triangles and polygons are rendered",
                                                        skippedPrimitives_, name_));
    if (!allHaveNormals_) mesh_.normals.clear();
    if (!anyHasUvs_) mesh_.uvs.clear();
    if (!anyResolved_) mesh_.faceMaterials.clear();
    return std::move(mesh_);
  }

  std::size_t droppedTriangles() const { return dropped_; }
  bool normalsMixed() const { return sawNormals_ && !allHaveNormals_; }

 private:
  std::uint32_t materialFor(unsigned fileMaterial) {
    if (!options_.resolveMaterial || fileMaterial >= scene_.mNumMaterials) return kInstanceMaterial;
    const auto cached = resolved_.find(fileMaterial);
    if (cached != resolved_.end()) return cached->second;
    const std::optional<std::uint32_t> id = options_.resolveMaterial(scene_.mMaterials[fileMaterial]->GetName().C_Str());
    const std::uint32_t out = id ? *id : kInstanceMaterial;
    resolved_.emplace(fileMaterial, out);
    return out;
  }

  void addMesh(const aiMesh& m, const Mat4& worldFromMesh) {
    if (Transform::isDegenerate(worldFromMesh))
      throw InputError(where_, fmt::format("mesh file {}: the node transform{} is degenerate (singular)", name_,
                                           partLabel(scene_, m)),
                       "fix the file's node matrices");
    const Transform t(worldFromMesh);
    const bool mirrors = glm::determinant(Mat3(worldFromMesh)) < 0.0f;
    const std::uint32_t base = std::uint32_t(mesh_.positions.size());
    const bool keepNormals = m.HasNormals() && options_.normals != MeshNormals::Flat;
    sawNormals_ = sawNormals_ || keepNormals;
    allHaveNormals_ = allHaveNormals_ && keepNormals;
    anyHasUvs_ = anyHasUvs_ || m.HasTextureCoords(0);

    for (unsigned v = 0; v < m.mNumVertices; ++v) {
      mesh_.positions.push_back(t.point(Vec3(m.mVertices[v].x, m.mVertices[v].y, m.mVertices[v].z)));
      if (keepNormals) {
        const Vec3 n = t.normal(Vec3(m.mNormals[v].x, m.mNormals[v].y, m.mNormals[v].z));
        const float length = glm::length(n);
        mesh_.normals.push_back(std::isfinite(length) && length > 0.0f ? n / length : Vec3(0.0f, 0.0f, 1.0f));
      } else {
        mesh_.normals.emplace_back(0.0f, 0.0f, 1.0f);  // placeholder; cleared unless every part has normals
      }
      mesh_.uvs.push_back(m.HasTextureCoords(0) ? Vec2(m.mTextureCoords[0][v].x, m.mTextureCoords[0][v].y)
                                                : Vec2(0.0f));
    }

    const std::uint32_t material = materialFor(m.mMaterialIndex);
    anyResolved_ = anyResolved_ || material != kInstanceMaterial;
    for (unsigned f = 0; f < m.mNumFaces; ++f) {
      const aiFace& face = m.mFaces[f];
      if (face.mNumIndices != 3) {
        ++skippedPrimitives_;
        continue;
      }
      std::uint32_t a = base + face.mIndices[0], b = base + face.mIndices[1], c = base + face.mIndices[2];
      if (mirrors) std::swap(b, c);  // keeps the front where the transformed normal points
      if (isDegenerateTriangle(mesh_.positions[a], mesh_.positions[b], mesh_.positions[c])) {
        ++dropped_;
        continue;
      }
      mesh_.indices.insert(mesh_.indices.end(), {a, b, c});
      mesh_.faceMaterials.push_back(material);
    }
  }

  const aiScene& scene_;
  const std::string& name_;
  const SourceLocation& where_;
  const MeshImportOptions& options_;
  TriangleMesh mesh_;
  std::map<unsigned, std::uint32_t> resolved_;
  std::size_t dropped_ = 0;
  std::size_t skippedPrimitives_ = 0;
  bool sawNormals_ = false;
  bool allHaveNormals_ = true;
  bool anyHasUvs_ = false;
  bool anyResolved_ = false;
};

// assimp says what it repaired only through its logger, which is one per
// process: imports take turns so that each hears only its own warnings.
std::mutex assimpLoggerMutex;

class WarningCollector : public Assimp::LogStream {
 public:
  explicit WarningCollector(std::vector<std::string>& out) : out_(out) {}
  void write(const char* message) override {
    std::string text(message);
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    out_.push_back(std::move(text));
  }

 private:
  std::vector<std::string>& out_;
};

template <class Import>
std::vector<std::string> collectAssimpWarnings(Import import) {
  std::vector<std::string> warnings;
  const std::lock_guard<std::mutex> lock(assimpLoggerMutex);
  // A program that embeds us may have its own logger: listen beside it.
  const bool ownLogger = Assimp::DefaultLogger::isNullLogger();
  if (ownLogger) Assimp::DefaultLogger::create("", Assimp::Logger::NORMAL, 0u);
  auto* collector = new WarningCollector(warnings);  // the logger owns attached streams until detached
  const unsigned severities = Assimp::Logger::Warn | Assimp::Logger::Err;
  Assimp::DefaultLogger::get()->attachStream(collector, severities);
  import();
  Assimp::DefaultLogger::get()->detachStream(collector, severities);
  delete collector;
  if (ownLogger) Assimp::DefaultLogger::kill();
  return warnings;
}

// Faces assimp dropped (a glTF index past its vertex buffer) would go
// missing from the picture without a word: refuse the file instead.
void refuseRepairs(const std::vector<std::string>& warnings, const std::string& name, const SourceLocation& where) {
  for (const std::string& warning : warnings) {
    if (warning.find("dropped") == std::string::npos && warning.find("out of range") == std::string::npos &&
        warning.find("out-of-range") == std::string::npos)
      continue;
    const std::size_t text = warning.find(": ");
    throw InputError(where,
                     fmt::format("mesh file {} is broken: the importer says \"{}\"", name,
                                 text == std::string::npos ? warning : warning.substr(text + 2)),
                     "repair the file (every index must name one of its vertices)");
  }
}

}  // namespace

TriangleMesh importMesh(const std::filesystem::path& file, const SourceLocation& where, Diagnostics& diagnostics,
                        const MeshImportOptions& options) {
  const std::string name = options.displayName.empty() ? file.string() : options.displayName;
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    throw InputError(where, fmt::format("mesh file {} not found (looked for {})", name, file.string()),
                     "check the path; relative paths start at the scene file's folder");
  if (Status s = checkInputFile(file, "mesh file", kMaxMeshFileBytes, "split the mesh into several files"); !s)
    throw InputError(where, s.message());
  if (!std::ifstream(file, std::ios::binary).good())
    throw InputError(where, fmt::format("mesh file {} cannot be read ({})", name, file.string()),
                     "check its permissions");
  if (lowerExtension(file) == ".obj") warnAboutMissingMaterialLibraries(file, name, diagnostics);
  checkPlyHeader(file, name, where);

  // Read raw first: our own checks name the face and vertex as the file
  // numbers them, and no step may touch an out-of-range index before that.
  Assimp::Importer importer;
  const aiScene* scene = nullptr;
  const std::vector<std::string> importWarnings =
      collectAssimpWarnings([&] { scene = importer.ReadFile(file.string(), 0); });
  if (scene == nullptr || scene->mRootNode == nullptr)
    throw InputError(where, fmt::format("mesh file {} could not be imported: {}", name, importer.GetErrorString()),
                     "use a valid OBJ, PLY, glTF 2 or other mesh file");
  refuseRepairs(importWarnings, name, where);
  validate(*scene, name, where);
  // Welding shares vertices between faces (OBJ gives each face its own);
  // normals are generated only when asked, and only where the file has none.
  unsigned steps = aiProcess_ValidateDataStructure | aiProcess_Triangulate | aiProcess_JoinIdenticalVertices;
  if (options.normals == MeshNormals::Generate) steps |= aiProcess_GenSmoothNormals;
  scene = importer.ApplyPostProcessing(steps);
  if (scene == nullptr)
    throw InputError(where, fmt::format("mesh file {} is not valid: {}", name, importer.GetErrorString()),
                     "use a valid OBJ, PLY, glTF 2 or other mesh file");

  MeshMerger merger(*scene, name, where, options);
  merger.addNode(*scene->mRootNode, Mat4(1.0f));
  if (merger.normalsMixed())
    diagnostics.warn("mesh-partial-normals", fmt::format("{} has vertex normals on some parts only; using flat "
                                                         "shading for all of it",
                                                         name));
  TriangleMesh mesh = merger.finish(diagnostics);
  if (merger.droppedTriangles() > 0)
    diagnostics.warn("zero-area-triangles", fmt::format("dropped {} zero-area triangle{} from {}",
                                                        merger.droppedTriangles(),
                                                        merger.droppedTriangles() == 1 ? "" : "s", name));
  if (mesh.triangleCount() == 0)
    throw InputError(where, fmt::format("mesh file {} holds no triangles with area", name),
                     "check that it is a surface mesh, not points or lines");
  mesh.name = name;
  mesh.smoothShading = !mesh.normals.empty();
  return mesh;
}

}  // namespace penumbra
