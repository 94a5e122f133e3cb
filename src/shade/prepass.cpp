#include "shadecast/shade/prepass.h"

#include <algorithm>
#include <atomic>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "shadecast/shade/interpolation.h"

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
  const std::vector<uint32_t>& material_of = mesh.vertex_materials;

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

// The specialised passes: items (faces or vertices) 16 at a time through the batch
// kernel, no layers (stride 1). `item(i, point, material)` says what item i is lit as,
// and returns false for an item nothing uses; the values are those lit() gives.
template <class Item>
void batched_pass(const Scene& scene, BatchKernel kernel, size_t count, Rgb* out, Item&& item) {
  constexpr size_t W = PointBatch::width;
  const Rgb ia = scene.desc.ambient;
  tbb::parallel_for(size_t(0), (count + W - 1) / W, [&](size_t chunk) {
    PointBatch batch;
    BatchSums sums;
    size_t index[W];
    Rgb ambient[W];
    int lanes = 0;
    for (size_t i = chunk * W; i < std::min(count, (chunk + 1) * W); ++i) {
      SurfacePoint s;
      const Material* m = nullptr;
      if (!item(i, s, m)) continue;
      batch.set(lanes, s, *m);
      index[lanes] = i;
      ambient[lanes] = ambient_term(m->ka, ia);
      ++lanes;
    }
    if (lanes == 0) return;
    batch.pad(lanes);
    kernel(batch, scene.lights, sums);
    for (int l = 0; l < lanes; ++l) out[index[l]] = sums.total(l, ambient[l]);
  });
}

void flat_pass_batched(const Scene& scene, BatchKernel kernel, const Mesh& mesh, MeshPrepass& out) {
  out.face.resize(mesh.triangles.size());
  const bool two_sided = scene.desc.two_sided;
  batched_pass(scene, kernel, mesh.triangles.size(), out.face.data(), [&](size_t t, SurfacePoint& s, const Material*& m) {
    const Triangle& tri = mesh.triangles[t];
    s.position = centroid(mesh.positions[tri.v[0]], mesh.positions[tri.v[1]], mesh.positions[tri.v[2]]);
    s.normal = mesh.face_normals[t];
    if (two_sided && faces_away(scene, mesh, t)) s.normal = -s.normal;
    s.to_eye = normalize_or(scene.camera.eye - s.position, s.normal);
    m = &mesh.materials[mesh.material_ids[t]];
    return true;
  });
}

void gouraud_pass_batched(const Scene& scene, BatchKernel kernel, const Mesh& mesh, MeshPrepass& out) {
  const size_t nv = mesh.positions.size();
  const std::vector<uint32_t>& material_of = mesh.vertex_materials;
  // Only the sides some triangle reads: a vertex is lit with N if a triangle facing the
  // eye uses it, with -N if one facing away does (two-sided). A closed mesh seen from
  // outside needs about one side per vertex, not two. A flag is set once per vertex
  // and side (an atomic or only where it is still clear), so marking is one pass.
  std::vector<uint8_t> sides(nv, 0);  // bit 0: front, bit 1: back
  std::atomic<bool> any_away{false};
  const bool two_sided = scene.desc.two_sided;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, mesh.triangles.size()), [&](const tbb::blocked_range<size_t>& r) {
    bool away_here = false;
    for (size_t t = r.begin(); t < r.end(); ++t) {
      const bool away = two_sided && faces_away(scene, mesh, t);
      away_here = away_here || away;
      const uint8_t bit = away ? 2 : 1;
      for (uint32_t v : mesh.triangles[t].v) {
        std::atomic_ref<uint8_t> flag(sides[v]);
        if (!(flag.load(std::memory_order_relaxed) & bit)) flag.fetch_or(bit, std::memory_order_relaxed);
      }
    }
    if (away_here) any_away.store(true, std::memory_order_relaxed);
  });
  for (int side = 0; side < (any_away ? 2 : 1); ++side) {
    std::vector<Rgb>& values = side == 0 ? out.vertex_front : out.vertex_back;
    values.resize(nv);
    const uint8_t bit = side == 0 ? 1 : 2;
    batched_pass(scene, kernel, nv, values.data(), [&](size_t v, SurfacePoint& s, const Material*& m) {
      if (!(sides[v] & bit)) return false;  // no triangle reads this side (or no triangle uses v)
      s.position = mesh.positions[v];
      s.normal = side == 0 ? mesh.normals[v] : -mesh.normals[v];
      s.to_eye = normalize_or(scene.camera.eye - s.position, s.normal);
      m = &mesh.materials[material_of[v]];
      return true;
    });
  }
}

}  // namespace

Prepass run_prepass(const Scene& scene, const LayerSet& layers, BatchKernel kernel) {
  Prepass pre;
  pre.meshes.resize(scene.meshes.size());
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    pre.meshes[i].stride = 1 + layers.count();
    if (kernel) {
      if (layers.count() != 0) throw std::logic_error("run_prepass: the batch kernels carry no layers");
      if (scene.desc.shading == ShadingMode::flat) flat_pass_batched(scene, kernel, scene.meshes[i], pre.meshes[i]);
      if (scene.desc.shading == ShadingMode::gouraud) gouraud_pass_batched(scene, kernel, scene.meshes[i], pre.meshes[i]);
      continue;
    }
    if (scene.desc.shading == ShadingMode::flat) flat_pass(scene, layers, scene.meshes[i], pre.meshes[i]);
    if (scene.desc.shading == ShadingMode::gouraud) gouraud_pass(scene, layers, scene.meshes[i], pre.meshes[i]);
  }
  return pre;
}

}  // namespace shadecast
