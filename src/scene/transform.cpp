// SPDX-License-Identifier: Apache-2.0
#include "scene/transform.h"

#include <cmath>
#include <numbers>
#include <utility>

#include <tbb/parallel_for.h>

namespace shadecast {

Transform Transform::from(const TransformDesc& d) {
  // Rodrigues' rotation matrix about the unit axis (x, y, z), computed in double.
  const double len = std::sqrt(double(d.rotate_axis.x) * d.rotate_axis.x +
                               double(d.rotate_axis.y) * d.rotate_axis.y +
                               double(d.rotate_axis.z) * d.rotate_axis.z);
  const double x = d.rotate_axis.x / len, y = d.rotate_axis.y / len, z = d.rotate_axis.z / len;
  const double a = double(d.rotate_deg) * std::numbers::pi / 180.0;
  const double c = std::cos(a), s = std::sin(a), t = 1 - c;
  const double r[3][3] = {{t * x * x + c, t * x * y - s * z, t * x * z + s * y},
                          {t * x * y + s * z, t * y * y + c, t * y * z - s * x},
                          {t * x * z - s * y, t * y * z + s * x, t * z * z + c}};
  const double sc[3] = {d.scale.x, d.scale.y, d.scale.z};
  Transform out{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      out.m[i][j] = r[i][j] * sc[j];
      out.n[i][j] = float(r[i][j] / sc[j]);
    }
  out.translate = d.translate;
  out.mirrors = sc[0] * sc[1] * sc[2] < 0;
  return out;
}

DVec3 Transform::point(DVec3 p) const {
  return DVec3{m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z,
               m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z,
               m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z} +
         translate;
}

Vec3 Transform::normal(Vec3 v) const {
  const Vec3 r{n[0][0] * v.x + n[0][1] * v.y + n[0][2] * v.z,
               n[1][0] * v.x + n[1][1] * v.y + n[1][2] * v.z,
               n[2][0] * v.x + n[2][1] * v.y + n[2][2] * v.z};
  return normalize_or(r, Vec3{0, 0, 0});
}

void apply_transform(const TransformDesc& desc, Mesh& mesh, DVec3 origin) {
  const Transform t = Transform::from(desc);
  const bool identity = desc.is_identity();
  tbb::parallel_for(size_t(0), mesh.positions.size(), [&](size_t i) {
    mesh.positions[i] = to_float(t.point(mesh.offset + to_double(mesh.positions[i])) - origin);
    if (!identity) mesh.normals[i] = t.normal(mesh.normals[i]);
  });
  mesh.offset = origin;
  if (t.mirrors)  // each triangle on its own: in parallel, as the positions
    tbb::parallel_for(size_t(0), mesh.triangles.size(),
                      [&](size_t i) { std::swap(mesh.triangles[i].v[1], mesh.triangles[i].v[2]); });
}

}  // namespace shadecast
