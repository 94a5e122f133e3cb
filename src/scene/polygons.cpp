#include "shadecast/scene/polygons.h"

#include <tbb/parallel_for.h>

namespace shadecast {

Vec3 newell_sum(const Vec3* positions, const uint32_t* corners, size_t n) {
  Vec3 sum{0, 0, 0};
  for (size_t i = 0; i < n; ++i) {
    const Vec3 a = positions[corners[i]], b = positions[corners[(i + 1) % n]];
    sum = sum + Vec3{(a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y)};
  }
  return sum;
}

Vec3 polygon_mean(const Mesh& m, uint32_t f) {
  const uint32_t* c = m.polygons.corners_of(f);
  const uint32_t n = m.polygons.corner_count(f);
  DVec3 sum{0, 0, 0};
  for (uint32_t i = 0; i < n; ++i) sum = sum + to_double(m.positions[c[i]]);
  return to_float(DVec3{sum.x / n, sum.y / n, sum.z / n});
}

size_t polygon_count(const std::vector<Mesh>& meshes) {
  size_t n = 0;
  for (const Mesh& m : meshes)
    for (size_t f = 0; f < m.polygons.face_count(); ++f) n += m.polygons.corner_count(uint32_t(f)) > 3;
  return n;
}

void compute_polygon_normals(Mesh& m) {
  MeshPolygons& p = m.polygons;
  p.normals.resize(p.face_count());
  tbb::parallel_for(size_t(0), p.face_count(), [&](size_t f) {
    const uint32_t face = uint32_t(f);
    p.normals[f] = normalize_or(newell_sum(m.positions.data(), p.corners_of(face), p.corner_count(face)), Vec3{0, 0, 0});
  });
}

}  // namespace shadecast
