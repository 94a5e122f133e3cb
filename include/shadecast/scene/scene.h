// The prepared scene: a SceneDesc with its meshes loaded, transformed into world space
// and given their normals, its spheres placed, and its lights turned into per-frame
// constants. Everything the renderer needs, in plain structs.
#pragma once

#include <functional>
#include <vector>

#include "shadecast/trace/camera.h"
#include "shadecast/scene/lights.h"
#include "shadecast/scene/mesh.h"
#include "shadecast/scene/scene_desc.h"

namespace shadecast {

// An exact sphere: intersected exactly, lit per pixel with N = (P - c) / r whatever
// the shading mode (the spec's ground truth for shading error).
struct Sphere {
  Vec3 center;
  float radius;
  Material material;
};

// All positions in a Scene (vertices, sphere centres, light positions, the eye) are
// relative to `origin`, the camera's position, taken in double: float keeps its full
// precision near the eye, where the image is made, however far the scene is from the
// world's origin (docs/numerics.md). The P AOV adds `origin` back.
struct Scene {
  SceneDesc desc;
  DVec3 origin;
  Camera camera;
  std::vector<Mesh> meshes;
  std::vector<Sphere> spheres;
  std::vector<Light> lights;

  size_t triangle_count() const;
  float size() const;  // diagonal of the geometry's bounding box (1 if it has none)
};

// Loads every mesh (OBJ + MTL), applies material overrides and transforms, computes
// normals, and prepares lights. Throws InputError for bad meshes or a sphere under a
// non-uniform scale (which would no longer be a sphere).
// `vertex_normals`: always (the default: the caller may switch the scene to any shading
// mode afterwards, as sheets, validation and the benchmarks do), or as_needed, for a
// render in the scene's own mode: flat and none then compute and keep none.
enum class VertexNormals { always, as_needed };
Scene prepare_scene(SceneDesc desc, VertexNormals vertex_normals = VertexNormals::always);

// The same with the meshes coming from `load_mesh` instead of OBJ files (the
// benchmarks generate theirs in memory); it gets each mesh object's description.
using MeshSource = std::function<Mesh(const ObjectDesc&)>;
Scene prepare_scene(SceneDesc desc, const MeshSource& load_mesh,
                    VertexNormals vertex_normals = VertexNormals::always);

}  // namespace shadecast
