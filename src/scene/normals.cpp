#include "shadecast/scene/normals.h"

#include <tbb/parallel_for.h>

namespace shadecast {

Vec3 face_normal(Vec3 p0, Vec3 p1, Vec3 p2) {
  return normalize_or(cross(p1 - p0, p2 - p0), Vec3{0, 0, 0});
}

std::vector<uint32_t> vertex_material_ids(const Mesh& mesh) {
  std::vector<uint32_t> material_of(mesh.positions.size(), no_index);
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (uint32_t v : mesh.triangles[t].v)
      if (material_of[v] == no_index) material_of[v] = mesh.material_ids[t];
  return material_of;
}

void prepare_mesh(Mesh& mesh, bool vertex_normals) {
  mesh.vertex_materials = vertex_material_ids(mesh);
  mesh.material_in_use.assign(mesh.materials.size(), false);
  for (uint32_t id : mesh.material_ids) mesh.material_in_use[id] = true;
  const size_t nt = mesh.triangles.size();
  mesh.face_normals.resize(nt);
  tbb::parallel_for(size_t(0), nt, [&](size_t t) {
    const Triangle& tri = mesh.triangles[t];
    mesh.face_normals[t] =
        face_normal(mesh.positions[tri.v[0]], mesh.positions[tri.v[1]], mesh.positions[tri.v[2]]);
  });

  if (!vertex_normals) {  // flat and none never read them: no averaging, no memory
    std::vector<Vec3>().swap(mesh.normals);
    return;
  }
  bool any_missing = false;
  for (const Vec3& n : mesh.normals) any_missing = any_missing || n == Vec3{0, 0, 0};
  if (!any_missing) return;

  // Sum per OBJ position, in triangle order (serial, so the sum's rounding does not
  // depend on the thread count).
  std::vector<Vec3> sum(mesh.position_count, Vec3{0, 0, 0});
  std::vector<Vec3> first(mesh.position_count, Vec3{0, 0, 0});
  for (size_t t = 0; t < nt; ++t) {
    const Vec3 n = mesh.face_normals[t];
    if (n == Vec3{0, 0, 0}) continue;
    for (uint32_t v : mesh.triangles[t].v) {
      const uint32_t p = mesh.position_id[v];
      sum[p] = sum[p] + n;
      if (first[p] == Vec3{0, 0, 0}) first[p] = n;
    }
  }
  for (size_t v = 0; v < mesh.normals.size(); ++v) {
    if (!(mesh.normals[v] == Vec3{0, 0, 0})) continue;
    const uint32_t p = mesh.position_id[v];
    const Vec3 fallback = first[p] == Vec3{0, 0, 0} ? Vec3{0, 0, 1} : first[p];
    mesh.normals[v] = normalize_or(sum[p], fallback, cancelled_length2);
  }
}

}  // namespace shadecast
