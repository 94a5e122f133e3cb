#include "shadecast/prepass.h"

#include <atomic>

#include <tbb/parallel_for.h>

#include "shadecast/interpolation.h"

namespace shadecast {
namespace {

// Lights one item at P with normal N into out[0, stride): colour, then layers.
void lit(const Scene& scene, const LayerSet& layers, Vec3 p, Vec3 n, const Material& m, Rgb* out) {
  const Vec3 v = normalize_or(scene.camera.eye - p, n);
  out[0] = shade_with_layers({p, n, v}, m, scene.lights, scene.desc.ambient, scene.desc.specular_model,
                             layers, out + 1);
}

bool faces_away(const Scene& scene, const Mesh& mesh, size_t t) {
  return faces_away(mesh.face_normals[t], mesh.positions[mesh.triangles[t].v[0]], scene.camera.eye);
}

void flat_pass(const Scene& scene, const LayerSet& layers, const Mesh& mesh, MeshPrepass& out) {
  out.face.resize(mesh.triangles.size() * out.stride);
  const bool two_sided = scene.desc.two_sided;
  tbb::parallel_for(size_t(0), mesh.triangles.size(), [&](size_t t) {
    const Triangle& tri = mesh.triangles[t];
    const Vec3 c = centroid(mesh.positions[tri.v[0]], mesh.positions[tri.v[1]], mesh.positions[tri.v[2]]);
    Vec3 n = mesh.face_normals[t];
    if (two_sided && faces_away(scene, mesh, t)) n = -n;
    lit(scene, layers, c, n, mesh.materials[mesh.material_ids[t]], &out.face[t * out.stride]);
  });
}

void gouraud_pass(const Scene& scene, const LayerSet& layers, const Mesh& mesh, MeshPrepass& out) {
  const size_t nv = mesh.positions.size();
  const std::vector<uint32_t> material_of = vertex_material_ids(mesh);

  std::atomic<bool> any_away{false};
  if (scene.desc.two_sided) {
    tbb::parallel_for(size_t(0), mesh.triangles.size(), [&](size_t t) {
      if (faces_away(scene, mesh, t)) any_away.store(true, std::memory_order_relaxed);
    });
  }
  const size_t k = out.stride;
  out.vertex_front.resize(nv * k);
  if (any_away) out.vertex_back.resize(nv * k);
  tbb::parallel_for(size_t(0), nv, [&](size_t v) {
    if (material_of[v] == 0xFFFFFFFFu) return;  // used by no triangle
    const Material& m = mesh.materials[material_of[v]];
    lit(scene, layers, mesh.positions[v], mesh.normals[v], m, &out.vertex_front[v * k]);
    if (any_away) lit(scene, layers, mesh.positions[v], -mesh.normals[v], m, &out.vertex_back[v * k]);
  });
}

}  // namespace

std::vector<uint32_t> vertex_material_ids(const Mesh& mesh) {
  std::vector<uint32_t> material_of(mesh.positions.size(), 0xFFFFFFFFu);
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (uint32_t v : mesh.triangles[t].v)
      if (material_of[v] == 0xFFFFFFFFu) material_of[v] = mesh.material_ids[t];
  return material_of;
}

Prepass run_prepass(const Scene& scene, const LayerSet& layers) {
  Prepass pre;
  pre.meshes.resize(scene.meshes.size());
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    pre.meshes[i].stride = 1 + layers.count();
    if (scene.desc.shading == ShadingMode::flat) flat_pass(scene, layers, scene.meshes[i], pre.meshes[i]);
    if (scene.desc.shading == ShadingMode::gouraud) gouraud_pass(scene, layers, scene.meshes[i], pre.meshes[i]);
  }
  return pre;
}

}  // namespace shadecast
