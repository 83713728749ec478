// The objects section and its scene graph. Groups compose transforms down the
// tree (a leaf's worldFromObject = group_1 * ... * group_n * leaf) and pass
// their "material" to leaves that name none. Quads and polygons are stored in
// world space; analytic shapes keep their parameters with the composed
// transform; meshes go through MeshLibrary for instancing.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "engine/mesh_import.h"
#include "engine/polygon_triangulate.h"
#include "engine/scene_loader_csg.h"
#include "engine/scene_loader_keys.h"
#include "engine/scene_loader_meshes.h"
#include "engine/scene_loader_parts.h"

namespace penumbra::scene_detail {
namespace {

// Vertices further than this fraction of the polygon's diameter from its
// best-fit plane make it non-planar: well above float rounding (1e-7), well
// below anything a radiosity patch could absorb.
constexpr double kPlanarityTolerance = 1e-4;

/// Edges {i, j} of `vertex` (numbered as in the file) cross: a bow-tie or figure-eight.
[[noreturn]] void failCrossingEdges(const std::array<std::size_t, 2>& edges, const std::vector<std::size_t>& vertex,
                                    const Node& node, const char* kind) {
  const std::size_t n = vertex.size();
  const auto edge = [&](std::size_t e) { return fmt::format("{} to {}", vertex[e], vertex[(e + 1) % n]); };
  std::string fix = "list the vertices in order around the boundary, counter-clockwise seen from the front";
  // In a quad the crossing edges are opposite; swapping the two vertices
  // between them untwists it.
  if (n == 4) {
    const std::size_t a = vertex[(edges[0] + 1) % n], b = vertex[edges[1]];
    fix += fmt::format(" (here: swap vertices {} and {})", std::min(a, b), std::max(a, b));
  }
  node.fail(fmt::format("the {}'s edges cross each other: the edge from vertex {} crosses the edge from vertex {} "
                        "(counting from 0), a bow-tie or figure-eight shape",
                        kind, edge(edges[0]), edge(edges[1])),
            fix);
}

/// A quad's or polygon's vertices in world space, as the loader takes them in.
struct PolygonVertices {
  std::vector<Vec3> points;
  std::vector<std::size_t> fileIndex;  // each point's place in the file's list, so messages number them as it does
  bool splitIsIntended = false;        // "non_planar": "split": the file knows it is non-planar
};

/// A quad's or polygon's "non_planar": absent, or "split", the one thing the loader does with a non-planar one.
bool readSplitIsIntended(const ObjectReader& r, const char* kind) {
  const auto value = r.get("non_planar");
  if (!value) return false;
  const std::string written = readString(*value);
  if (written != "split")
    value->fail(fmt::format("unknown value \"{}\"", written),
                fmt::format("the only accepted value is \"split\" (a non-planar {} is split into planar triangles, "
                            "and the key says that is intended, so no warning); leave the key out to be warned",
                            kind));
  return true;
}

struct Context {
  Transform worldFromParent;
  std::optional<MaterialId> material;  // the nearest enclosing group's
};

class ObjectWalker {
 public:
  ObjectWalker(Scene& scene, const std::filesystem::path& baseFolder, Diagnostics& diagnostics, MaterialUse& used)
      : scene_(scene), baseFolder_(baseFolder), diagnostics_(diagnostics), used_(used) {}

  void readList(const Node& list, const Context& context) {
    const std::size_t count = requireArray(list, 0, "objects");
    for (std::size_t i = 0; i < count; ++i) readObject(list.element(i), context);
  }

  void finish() { meshes_.addTo(scene_, diagnostics_, used_); }

 private:
  void readObject(const Node& node, const Context& context);
  void readPolygon(const ObjectReader& r, const Transform& world, MaterialId material, const std::string& name,
                   bool quad);
  void addPolygon(PolygonVertices vertices, MaterialId material, const std::string& name, const Node& node,
                  const char* kind);
  Shape readShape(const ObjectReader& r, const std::string& type);
  void readCsg(const Node& node, const Context& context);
  std::filesystem::path meshPath(const Node& fileNode) const;
  TriangleMesh readCsgMesh(const ObjectReader& r);

  MaterialId resolveMaterial(const Node& node) {
    const std::string name = readString(node);
    if (const auto id = scene_.findMaterial(name)) {
      used_[*id] = true;
      return *id;
    }
    const std::string suggestion = didYouMean(name, scene_.materialNames);
    node.fail(fmt::format("material \"{}\" is not defined", name),
              !suggestion.empty() ? suggestion
              : scene_.materialNames.empty()
                  ? std::string("define it in the \"materials\" section")
                  : fmt::format("define it in \"materials\" or use one of: {}", fmt::join(scene_.materialNames, ", ")));
  }

  Scene& scene_;
  const std::filesystem::path& baseFolder_;
  Diagnostics& diagnostics_;
  MaterialUse& used_;
  MeshLibrary meshes_;
};

void ObjectWalker::readObject(const Node& node, const Context& context) {
  if (!node.json().is_object()) node.fail(fmt::format("expected an object {{\"type\": ...}}, got {}", describe(node.json())));
  if (!node.json().contains("type"))
    node.fail("an object needs a \"type\"", fmt::format("use one of: {}", fmt::join(keys::kObjectTypes, ", ")));
  const std::string type = readChoice(node.member("type"), keys::kObjectTypes);
  if (type == "csg") {
    readCsg(node, context);
    return;
  }

  const ObjectReader r(node, "a " + type, keys::objectKeysOf(type));

  const std::string name = r.has("name") ? readString(node.member("name")) : node.path();
  Transform world = context.worldFromParent;
  if (const auto t = r.get("transform")) {
    world = context.worldFromParent * readTransform(*t);
    if (Transform::isDegenerate(world.m))
      t->fail("combined with the enclosing groups' transforms, this transform is degenerate",
              "check the scales along the group chain");
  }
  std::optional<MaterialId> material = context.material;
  if (const auto m = r.get("material")) material = resolveMaterial(*m);

  if (type == "group") {
    readList(r.require("children"), {world, material});
    return;
  }
  if (!material)
    node.fail(fmt::format("this {} has no \"material\"", type),
              scene_.materialNames.empty()
                  ? std::string("define one under \"materials\" and name it here or on an enclosing group")
                  : fmt::format("name one of {} here or on an enclosing group", fmt::join(scene_.materialNames, ", ")));

  if (type == "quad" || type == "polygon") {
    readPolygon(r, world, *material, name, type == "quad");
  } else if (type == "mesh") {
    const Node fileNode = r.require("file");
    std::optional<bool> smooth;
    if (const auto s = r.get("smooth")) smooth = readBool(*s);
    meshes_.add({meshPath(fileNode), readString(fileNode), smooth, world, *material, name, fileNode.where()});
  } else {
    scene_.shapes.push_back({readShape(r, type), world, *material, name});
  }
}

void ObjectWalker::readPolygon(const ObjectReader& r, const Transform& world, MaterialId material,
                               const std::string& name, bool quad) {
  const Node list = r.require("vertices");
  const std::size_t count = requireArray(list, quad ? 4 : 3, "vertices [x, y, z]");
  if (quad && count != 4)
    list.fail(fmt::format("a quad has exactly 4 vertices, got {}", count), "use \"type\": \"polygon\" for more");
  const char* kind = quad ? "quad" : "polygon";
  PolygonVertices vertices;
  vertices.splitIsIntended = readSplitIsIntended(r, kind);
  vertices.points.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    vertices.points.push_back(world.point(readVec3(list.element(i))));
    vertices.fileIndex.push_back(i);
  }
  // A mirroring transform reverses the winding; reversing the list keeps the
  // front face on the side the transformed normal points to.
  if (glm::determinant(Mat3(world.m)) < 0.0f) {
    std::reverse(vertices.points.begin(), vertices.points.end());
    std::reverse(vertices.fileIndex.begin(), vertices.fileIndex.end());
  }
  addPolygon(std::move(vertices), material, name, r.node(), kind);
}

void ObjectWalker::addPolygon(PolygonVertices vertices, MaterialId material, const std::string& name,
                              const Node& node, const char* kind) {
  // Repeated vertices (a closing copy of the first, say) add nothing.
  std::vector<Vec3> distinct;
  std::vector<std::size_t> distinctFileIndex;
  for (std::size_t i = 0; i < vertices.points.size(); ++i)
    if (distinct.empty() || vertices.points[i] != distinct.back()) {
      distinct.push_back(vertices.points[i]);
      distinctFileIndex.push_back(vertices.fileIndex[i]);
    }
  if (distinct.size() > 1 && distinct.front() == distinct.back()) {
    distinct.pop_back();
    distinctFileIndex.pop_back();
  }

  // Before the area test: a bow-tie's two halves cancel in its net area, and
  // it is a mistake to report, not an empty polygon to drop.
  if (const auto crossing = crossingEdges(distinct)) failCrossingEdges(*crossing, distinctFileIndex, node, kind);
  if (isDegeneratePolygon(distinct)) {
    diagnostics_.warn("zero-area-polygon", fmt::format("{}: dropped {} \"{}\": it has zero area (its vertices are "
                                                       "collinear or coincide)",
                                                       node.where().str(), kind, name));
    return;
  }
  const double fit = nonPlanarity(distinct);
  if (fit > kPlanarityTolerance * polygonDiameter(distinct)) {
    const std::vector<TriangleIndices> triangles = triangulatePolygon(distinct);
    const double fromFirst = distanceFromFirstCornerPlane(distinct);
    const std::string message =
        fmt::format("{}: {} \"{}\" is non-planar by {:.3g} scene units (the farthest vertex from the plane of the "
                    "first three; {:.3g} from the best-fit plane); split into {} planar triangles",
                    node.where().str(), kind, name, fromFirst > 0.0 ? fromFirst : fit, fit, triangles.size());
    // The split is the same either way; the key only says the file expects it.
    if (vertices.splitIsIntended)
      spdlog::debug("{} (\"non_planar\": \"split\")", message);
    else
      diagnostics_.warn("non-planar-polygon", message);
    for (const TriangleIndices& t : triangles)
      scene_.polygons.push_back({{distinct[t[0]], distinct[t[1]], distinct[t[2]]}, material, name});
    return;
  }
  const std::size_t start = convexCornerStart(distinct);
  std::rotate(distinct.begin(), distinct.begin() + std::ptrdiff_t(start), distinct.end());
  scene_.polygons.push_back({std::move(distinct), material, name});
}

Shape ObjectWalker::readShape(const ObjectReader& r, const std::string& type) {
  const auto vec = [&](const char* key, Vec3 fallback) { return r.has(key) ? readVec3(r.node().member(key)) : fallback; };
  const auto radius = [&](const char* key, float fallback, bool zeroAllowed) {
    if (!r.has(key)) return fallback;
    const Node n = r.node().member(key);
    const float v = readFloat(n);
    if (v < 0.0f || (!zeroAllowed && v == 0.0f))
      n.fail(fmt::format("{} is {}, but a {}'s {} must be {}", key, number(v), type, key,
                         zeroAllowed ? "at least 0" : "positive"));
    return v;
  };

  if (type == "sphere") return Sphere{vec("center", Vec3(0.0f)), radius("radius", 1.0f, false)};
  if (type == "box") {
    const Box box{vec("min", Vec3(0.0f)), vec("max", Vec3(1.0f))};
    for (int axis = 0; axis < 3; ++axis)
      if (!(box.lower[axis] < box.upper[axis]))
        (r.has("max") ? r.node().member("max") : r.node())
            .fail(fmt::format("max {} is not above min {} along {}", vec3Text(box.upper), vec3Text(box.lower),
                              "xyz"[axis]),
                  "min is the lower corner and max the upper; every side must have positive length");
    return box;
  }
  if (type == "cylinder") {
    const Cylinder c{vec("base", Vec3(0.0f)), radius("radius", 1.0f, false), vec("top", Vec3(0.0f, 1.0f, 0.0f))};
    if (c.base == c.top)
      (r.has("top") ? r.node().member("top") : r.node())
          .fail(fmt::format("the cylinder's top equals its base {}, so it has no axis", vec3Text(c.base)),
                "base and top are the centres of the two caps");
    return c;
  }
  if (type == "cone") {
    const Cone c{vec("base", Vec3(0.0f)), radius("base_radius", 1.0f, true), vec("top", Vec3(0.0f, 1.0f, 0.0f)),
                 radius("top_radius", 0.0f, true)};
    if (c.base == c.top)
      (r.has("top") ? r.node().member("top") : r.node())
          .fail(fmt::format("the cone's top equals its base {}, so it has no axis", vec3Text(c.base)),
                "base and top are the centres of the two caps");
    if (c.baseRadius == 0.0f && c.topRadius == 0.0f)
      r.node().fail("both radii of the cone are 0, so it has no volume", "give base_radius or top_radius a positive value");
    return c;
  }
  // A plane is the half-space behind it: its normal points out of the solid.
  Vec3 normal(0.0f, 1.0f, 0.0f);
  if (r.has("normal")) {
    const Node n = r.node().member("normal");
    normal = readVec3(n);
    if (normal == Vec3(0.0f)) n.fail("the plane's normal is the zero vector", "use e.g. [0, 1, 0]");
  }
  normal = glm::normalize(normal);
  return Plane{normal, glm::dot(normal, vec("point", Vec3(0.0f)))};
}

void ObjectWalker::readCsg(const Node& node, const Context& context) {
  CsgReadContext csg{context.worldFromParent, context.material,
                     [this](const Node& n) { return resolveMaterial(n); },
                     [this](const ObjectReader& r, const std::string& type) { return readShape(r, type); },
                     [this](const ObjectReader& r) { return readCsgMesh(r); }, &diagnostics_};
  scene_.csgs.push_back(readCsgTree(node, csg));
}

std::filesystem::path ObjectWalker::meshPath(const Node& fileNode) const {
  const std::string written = readString(fileNode);
  if (written.empty()) fileNode.fail("the mesh file name is empty");
  std::filesystem::path file = std::filesystem::path(written);
  if (file.is_relative()) file = baseFolder_ / file;
  std::error_code ec;
  const std::filesystem::path canonical = std::filesystem::weakly_canonical(file, ec);
  return ec ? file.lexically_normal() : canonical;
}

// A CSG leaf's mesh is its own copy, in the file's space: the tree holds
// its leaves, and the leaf's transform stays on its node.
TriangleMesh ObjectWalker::readCsgMesh(const ObjectReader& r) {
  const Node fileNode = r.require("file");
  MeshImportOptions options;
  if (const auto s = r.get("smooth")) options.normals = readBool(*s) ? MeshNormals::Generate : MeshNormals::Flat;
  options.displayName = readString(fileNode);
  TriangleMesh mesh = importMesh(meshPath(fileNode), fileNode.where(), diagnostics_, options);
  mesh.name = options.displayName;
  return mesh;
}

}  // namespace

void readObjects(const Node& node, Scene& scene, const std::filesystem::path& baseFolder, Diagnostics& diagnostics,
                 MaterialUse& used) {
  ObjectWalker walker(scene, baseFolder, diagnostics, used);
  walker.readList(node, Context{});
  walker.finish();
}

}  // namespace penumbra::scene_detail
