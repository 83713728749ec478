#pragma once
// Polygons as the scene format gives them: planarity, simplicity and ear-
// clipping triangulation. Everything here works on the projection onto the
// plane of Newell's normal, which is defined (and orients the polygon) even
// when the vertices are not coplanar or the first corner is reflex; only the
// crossing test falls back to another normal where Newell's cancels out.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "engine/math.h"

namespace penumbra {

using TriangleIndices = std::array<std::uint32_t, 3>;

/// Newell's normal: twice the vector area of the polygon. Its direction is the
/// side from which the vertices run counter-clockwise, and it is exact for
/// planar polygons of any shape; its length is zero for degenerate ones.
DVec3 newellNormal(const std::vector<Vec3>& vertices);

/// Area of the polygon's projection onto its Newell plane (its area when planar).
double polygonArea(const std::vector<Vec3>& vertices);

/// The largest distance of a vertex from the best-fit plane: the plane through
/// the centroid with Newell's normal. 0 for a planar polygon (and for
/// degenerate ones, which have no plane).
double nonPlanarity(const std::vector<Vec3>& vertices);

/// The largest distance of a vertex from the plane through the first three,
/// the plane whose normal (v1 - v0) x (v2 - v0) the design uses as a
/// polygon's front. For a twisted quad this is the height of the fourth
/// vertex above the others' plane, the figure usually quoted (about four
/// times nonPlanarity for a symmetric twist). 0 when v0, v1, v2 are collinear.
double distanceFromFirstCornerPlane(const std::vector<Vec3>& vertices);

/// The diagonal of the polygon's bounding box: the length scale against which
/// the relative tolerances here are measured.
double polygonDiameter(const std::vector<Vec3>& vertices);

/// True when the area is negligible against the diameter squared (collinear or
/// coincident vertices), so that no plane or normal can be trusted.
bool isDegeneratePolygon(const std::vector<Vec3>& vertices);

/// True when a triangle's area is negligible against its longest edge squared.
bool isDegenerateTriangle(const Vec3& a, const Vec3& b, const Vec3& c);

/// The normal (b - a) x (c - a) of a wide triangle of vertices: a = v0, b the
/// vertex farthest from a, c the vertex farthest from the line ab. A normal
/// of the polygon's plane that, unlike Newell's, does not cancel when parts
/// of the polygon wind opposite ways (a bow-tie's two halves); zero when the
/// vertices are collinear or coincide.
DVec3 spanningNormal(const std::vector<Vec3>& vertices);

/// True when the vertices lie on one line or coincide (the spanning
/// triangle's area is negligible against the diameter squared), so the
/// polygon spans no plane at all. Unlike isDegeneratePolygon this is false
/// for a bow-tie, whose halves cancel in the area but which is wide.
bool isCollinearPolygon(const std::vector<Vec3>& vertices);

/// Two non-adjacent edges that cross or touch, as edge indices {i, j} with
/// i < j (edge k runs from vertex k to vertex k + 1, the last one back to 0);
/// nullopt when there are none. Seen along Newell's normal, or along the
/// spanningNormal where Newell's vanishes (a symmetric bow-tie), so a
/// self-intersection is found whatever its net area. Collinear vertices of
/// zero area cross nothing: nullopt.
std::optional<std::array<std::size_t, 2>> crossingEdges(const std::vector<Vec3>& vertices);

/// True when no two non-adjacent edges of the projected polygon cross or touch.
/// Ear clipping is only meaningful for simple polygons.
bool isSimplePolygon(const std::vector<Vec3>& vertices);

/// Ear-clipping triangulation of a simple polygon (convex or concave), in the
/// projection onto its Newell plane, so it also splits non-planar polygons.
/// Triangles index the input and keep its winding: each is counter-clockwise
/// seen from the side Newell's normal points to. Collinear vertices produce no
/// zero-area slivers. Degenerate polygons give no triangles.
std::vector<TriangleIndices> triangulatePolygon(const std::vector<Vec3>& vertices);

/// The index at which to start the vertex list so that the corner at the new
/// v1 is strictly convex: then (v1 - v0) x (v2 - v0) points along Newell's
/// normal, as the design's front-face rule needs, even for concave polygons.
/// Returns 0 when the given order already works; otherwise the start with
/// the best-conditioned normal.
std::size_t convexCornerStart(const std::vector<Vec3>& vertices);

}  // namespace penumbra
