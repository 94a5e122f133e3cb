// From a primary hit to the surface a shading mode sees there, in one place for every
// kernel: the hit point and the vector to the eye, the normal on the side the eye sees
// (two-sided rule), and either the point to light (Phong triangles, exact spheres) or
// the values the pre-pass already computed (flat: the face's; Gouraud: the vertices'
// interpolated with the hit's barycentrics; none: the material's unlit colour). Plain
// structs only (no Embree), so it is unit-tested on its own.
#pragma once

#include "shadecast/scene/scene.h"
#include "shadecast/shade/interpolation.h"
#include "shadecast/shade/prepass.h"
#include "shadecast/trace/accel.h"
#include "shadecast/trace/camera.h"

namespace shadecast {

// What a frame's surfaces are reconstructed from.
struct SurfaceContext {
  const Scene& scene;
  const Prepass& prepass;
  const Camera& camera;
  bool two_sided = true;
  bool screen_space = false;  // Interpolation::screen: the lecture's scanline weights
  uint32_t sphere_geometry = 0;
};

struct Surface {
  // The ray's true hit point, eye + t dir (the spec), and V = -dir: set for a point to
  // light, and for any hit where `want_position` (the P AOV); otherwise unset.
  Vec3 position;
  Vec3 to_eye;
  // The shading normal on the side the eye sees: an exact sphere's, Phong's
  // interpolated one, the face normal for flat and none; for Gouraud the interpolated
  // one only where `want_normal` (the N AOV), otherwise unset.
  Vec3 normal;
  const Material* material = nullptr;  // set: a point to light per pixel
  const Rgb* values = nullptr;         // otherwise: its colour, then its layers
};

// `stride` is the pre-pass's (1 + the layers carried; a compile-time 1 for the
// specialised kernels, so their indexing folds away); `scratch` holds that many values
// (Gouraud interpolates into it).
template <ShadingMode M>
SHADECAST_INLINE Surface surface_at(const SurfaceContext& c, const Hit& h, Vec3 dir, bool want_normal,
                                    bool want_position, size_t stride, Rgb* scratch) {
  Surface s;
  const Vec3 eye = c.camera.eye;
  // Only what the hit needs is computed: none and flat, the bulk of their hits, read a
  // value and nothing else (measured: 0.05 of the floor on none).
  auto place = [&] {
    s.position = eye + h.t * dir;
    s.to_eye = -dir;
  };
  if (M == ShadingMode::phong || want_position) place();
  if (h.geom == c.sphere_geometry) {
    if (M != ShadingMode::phong && !want_position) place();
    // Exact spheres are lit per pixel with their exact normal, (P - c) / r renormalised
    // (P carries the ray's rounding), whatever the shading mode.
    const Sphere& sphere = c.scene.spheres[h.prim];
    const Vec3 n = normalize_or(s.position - sphere.center, s.to_eye);
    s.normal = c.two_sided && dot(n, s.to_eye) < 0 ? -n : n;  // seen from inside
    s.material = &sphere.material;
    return s;
  }
  const Mesh& mesh = c.scene.meshes[h.geom];
  const MeshPrepass& pre = c.prepass.meshes[h.geom];
  // The two-sided test reads the triangle's corner and face normal: two cache misses a
  // hit, paid by none and flat only when the N AOV is wanted.
  auto seen_face_normal = [&](const Triangle& tri, bool& flip) {
    const Vec3 ng = mesh.face_normals[h.prim];
    flip = c.two_sided && faces_away(ng, mesh.positions[tri.v[0]], eye);
    return ng;
  };
  if constexpr (M == ShadingMode::none || M == ShadingMode::flat) {
    if (want_normal) {
      bool flip;
      const Vec3 ng = seen_face_normal(mesh.triangles[h.prim], flip);
      s.normal = flip ? -ng : ng;
    }
    if constexpr (M == ShadingMode::flat) s.values = &pre.face[h.prim * stride];
    else if (stride == 1) s.values = &mesh.materials[mesh.material_ids[h.prim]].kd;  // the unlit colour, no layers
    else s.values = &pre.unlit[mesh.material_ids[h.prim] * stride];
    return s;
  } else {
    const Triangle& tri = mesh.triangles[h.prim];
    bool flip;
    const Vec3 ng = seen_face_normal(tri, flip);
    const Vec3 p0 = mesh.positions[tri.v[0]];
    Barycentrics b = from_hit_uv(h.u, h.v);
    if (c.screen_space)
      b = to_screen_space(b, c.camera.view_depth(p0), c.camera.view_depth(mesh.positions[tri.v[1]]),
                          c.camera.view_depth(mesh.positions[tri.v[2]]));
    if (M == ShadingMode::phong || want_normal) {
      const Vec3 n = phong_normal(mesh.normals[tri.v[0]], mesh.normals[tri.v[1]], mesh.normals[tri.v[2]], b, ng);
      s.normal = flip ? -n : n;
    }
    if constexpr (M == ShadingMode::gouraud) {
      const size_t k = stride;
      const Rgb* side = (flip ? pre.vertex_back : pre.vertex_front).data();
      const Rgb *c0 = side + tri.v[0] * k, *c1 = side + tri.v[1] * k, *c2 = side + tri.v[2] * k;
      for (size_t j = 0; j < k; ++j) scratch[j] = interpolate(c0[j], c1[j], c2[j], b);
      s.values = scratch;
    } else {
      s.material = &mesh.materials[mesh.material_ids[h.prim]];
    }
    return s;
  }
}

}  // namespace shadecast
