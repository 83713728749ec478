#include "radiosity/display.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>

#include "radiosity/adaptive.h"
#include "radiosity/zbuffer.h"

namespace penumbra {
namespace {

/// Barycentric interpolation in triangle (a, b, c) of the values at its corners, at p in its plane.
DVec3 interpolate(const DVec3& p, const DVec3& a, const DVec3& b, const DVec3& c, const DVec3& va, const DVec3& vb,
                  const DVec3& vc) {
  const DVec3 n = glm::cross(b - a, c - a);
  const double area = glm::dot(n, n);
  if (area <= 0.0) return va;
  const double wb = glm::dot(glm::cross(p - a, c - a), n) / area;
  const double wc = glm::dot(glm::cross(b - a, p - a), n) / area;
  return (1.0 - wb - wc) * va + wb * vb + wc * vc;
}

}  // namespace

std::vector<DVec3> vertexRadiosity(const RadiosityMesh& mesh, std::span<const DVec3> elementRadiosity) {
  std::vector<DVec3> sum(mesh.vertices.size(), DVec3(0.0));
  std::vector<double> weight(mesh.vertices.size(), 0.0);
  for (std::size_t e = 0; e < mesh.size(); ++e) {
    const Element& el = mesh.elements[e];
    for (std::uint32_t k = 0; k < el.vertexCount; ++k) {
      sum[el.vertices[k]] += el.area * elementRadiosity[e];
      weight[el.vertices[k]] += el.area;
    }
  }
  for (std::size_t v = 0; v < sum.size(); ++v)
    if (weight[v] > 0.0) sum[v] /= weight[v];
  snapHangingVertices(mesh, sum);
  return sum;
}

DVec3 interpolateInElement(const RadiosityMesh& mesh, std::size_t element, const DVec3& p,
                           std::span<const DVec3> vertexB) {
  const Element& el = mesh.elements[element];
  const DVec3& a = mesh.corner(el, 0);
  if (el.vertexCount == 3)
    return interpolate(p, a, mesh.corner(el, 1), mesh.corner(el, 2), vertexB[el.vertices[0]], vertexB[el.vertices[1]],
                       vertexB[el.vertices[2]]);
  const DVec3& c = mesh.corner(el, 2);
  const bool first = glm::dot(glm::cross(c - a, p - a), el.normal) <= 0.0;
  const std::uint32_t k = first ? 1 : 3;
  return first ? interpolate(p, a, mesh.corner(el, k), c, vertexB[el.vertices[0]], vertexB[el.vertices[k]],
                             vertexB[el.vertices[2]])
               : interpolate(p, a, c, mesh.corner(el, k), vertexB[el.vertices[0]], vertexB[el.vertices[2]],
                             vertexB[el.vertices[k]]);
}

Image renderRadiosityImage(const RadiosityMesh& mesh, std::span<const DVec3> vertexB, const Camera& camera,
                           int supersampling) {
  const CameraFrame frame(camera);
  const int s = std::max(1, supersampling);
  const int width = camera.width * s, height = camera.height * s;
  Frustum frustum;
  frustum.top = frame.tanHalfFovY;
  frustum.bottom = -frustum.top;
  frustum.right = frame.tanHalfFovY * frame.aspect;
  frustum.left = -frustum.right;
  Bounds3 bounds;
  for (const DVec3& v : mesh.vertices) bounds.extend(Vec3(v));
  frustum.nearDistance = 1e-6 * std::max(1e-12, double(glm::length(bounds.diagonal())));
  ZBuffer z(width, height, frustum);

  const DVec3 eye(frame.eye), right(frame.right), up(frame.upward), back(frame.back);
  std::array<DVec3, 4> corners;
  for (std::size_t e = 0; e < mesh.size(); ++e) {
    const Element& el = mesh.elements[e];
    for (std::uint32_t k = 0; k < el.vertexCount; ++k) {
      const DVec3 d = mesh.corner(el, k) - eye;
      corners[k] = DVec3(glm::dot(d, right), glm::dot(d, up), glm::dot(d, back));
    }
    // One-sided patches: only fronts are visible, as in the ray tracer.
    z.drawPolygon(std::span<const DVec3>(corners.data(), el.vertexCount), std::uint32_t(e), CullMode::Back);
  }

  Image image(camera.width, camera.height);
  const double scale = 1.0 / (double(kPi) * s * s);
  tbb::parallel_for(tbb::blocked_range<int>(0, camera.height), [&](const tbb::blocked_range<int>& rows) {
    for (int row = rows.begin(); row != rows.end(); ++row)
      for (int x = 0; x < camera.width; ++x) {
        DVec3 radiance(0.0);
        for (int sy = 0; sy < s; ++sy)
          for (int sx = 0; sx < s; ++sx) {
            const int zx = x * s + sx, zy = height - 1 - (row * s + sy);  // the z-buffer's y grows upwards
            const std::uint32_t id = z.id(zx, zy);
            if (id == ZBuffer::kEmpty) continue;
            const Element& el = mesh.elements[id];
            // The pixel centre's ray meets the element's plane at p.
            const double u = frustum.left + (zx + 0.5) * (frustum.right - frustum.left) / width;
            const double v = frustum.bottom + (zy + 0.5) * (frustum.top - frustum.bottom) / height;
            const DVec3 dir = u * right + v * up - back;
            const double t = glm::dot(el.centroid - eye, el.normal) / glm::dot(dir, el.normal);
            radiance += interpolateInElement(mesh, id, eye + t * dir, vertexB);
          }
        image.at(x, row) = Rgb(radiance * scale);
      }
  });
  return image;
}

}  // namespace penumbra
