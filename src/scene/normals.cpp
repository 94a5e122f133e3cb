#include "shadecast/scene/normals.h"

#include <tbb/parallel_for.h>

#include "shadecast/scene/polygons.h"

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

namespace {

// Replaces every zero entry of `normals` with the lecture's N_v: the sum of the unit
// normals of the faces `for_each_face(add)` hands over (add(normal, corners, count),
// in a fixed order: serial, so the sum's rounding does not depend on the thread count),
// gathered per OBJ position, normalised. Zero-area faces contribute nothing.
template <class ForEachFace>
void average_normals(const Mesh& mesh, std::vector<Vec3>& normals, ForEachFace&& for_each_face) {
  std::vector<Vec3> sum(mesh.position_count, Vec3{0, 0, 0});
  std::vector<Vec3> first(mesh.position_count, Vec3{0, 0, 0});
  for_each_face([&](Vec3 n, const uint32_t* corners, uint32_t count) {
    if (n == Vec3{0, 0, 0}) return;
    for (uint32_t i = 0; i < count; ++i) {
      const uint32_t p = mesh.position_id[corners[i]];
      sum[p] = sum[p] + n;
      if (first[p] == Vec3{0, 0, 0}) first[p] = n;
    }
  });
  for (size_t v = 0; v < normals.size(); ++v) {
    if (!(normals[v] == Vec3{0, 0, 0})) continue;
    const uint32_t p = mesh.position_id[v];
    const Vec3 fallback = first[p] == Vec3{0, 0, 0} ? Vec3{0, 0, 1} : first[p];
    normals[v] = normalize_or(sum[p], fallback, cancelled_length2);
  }
}

}  // namespace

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

  if (!mesh.polygons.empty()) compute_polygon_normals(mesh);

  if (!vertex_normals) {  // flat and none never read them: no averaging, no memory
    std::vector<Vec3>().swap(mesh.normals);
    return;
  }
  bool any_missing = false;
  for (const Vec3& n : mesh.normals) any_missing = any_missing || n == Vec3{0, 0, 0};
  if (!any_missing) return;

  if (!mesh.polygons.empty()) {
    // The lecture's N_v counts each polygon once at each of its corners; rendering
    // `polygons: "triangles"` counts each triangle instead (mesh.h, triangle_normals).
    mesh.triangle_normals = mesh.normals;
    average_normals(mesh, mesh.triangle_normals, [&](auto&& add) {
      for (size_t t = 0; t < nt; ++t) add(mesh.face_normals[t], mesh.triangles[t].v, 3);
    });
    average_normals(mesh, mesh.normals, [&](auto&& add) {
      const MeshPolygons& p = mesh.polygons;
      for (size_t t = 0; t < nt; ++t) {
        const uint32_t f = p.face_of[t];
        if (t > 0 && p.face_of[t - 1] == f) continue;  // a polygon once, at its first triangle
        if (p.corner_count(f) == 3) add(mesh.face_normals[t], mesh.triangles[t].v, 3);
        else add(p.normals[f], p.corners_of(f), p.corner_count(f));
      }
    });
  } else {
    average_normals(mesh, mesh.normals, [&](auto&& add) {
      for (size_t t = 0; t < nt; ++t) add(mesh.face_normals[t], mesh.triangles[t].v, 3);
    });
  }
}

}  // namespace shadecast
