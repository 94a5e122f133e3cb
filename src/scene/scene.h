// SPDX-License-Identifier: Apache-2.0
// The prepared scene, what is rendered: a SceneDesc with its meshes loaded, transformed
// into world space and given their normals, its spheres placed, and its lights turned
// into the constants the equation needs. Everything the renderer reads, in plain
// structs, and const once prepared: how it is rendered (render_settings.h) is passed
// to every stage beside it.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "scene/lights.h"
#include "scene/mesh.h"
#include "scene/scene_desc.h"

namespace shadecast {

class TextureSampler;  // scene/texture_sampler.h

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
  std::string path;  // the scene file, for messages
  DVec3 origin;      // the loaded camera's position
  // How the scene file asks to be rendered (its camera, shading, ...): a starting
  // point that callers copy and change, never the scene itself.
  RenderSettings settings;
  Rgb ambient{0, 0, 0};     // Ia
  Rgb background{0, 0, 0};  // where a sample hits nothing
  size_t object_count = 0;  // objects of the scene file (meshes + spheres)
  std::vector<Mesh> meshes;
  std::vector<Sphere> spheres;
  std::vector<Light> lights;
  // The texture files the meshes' maps name, each once (the maps' indices are into
  // it), and the sampler that looks them up: opened by prepare_scene only where there
  // are any (scene/texture_plugin.h), so a scene without maps never loads the
  // texture system.
  std::vector<TextureFile> textures;
  std::vector<TextureFile> missing_textures;  // not found under --missing-textures warn (Mesh's)
  std::shared_ptr<const TextureSampler> texture_sampler;
  // What the scene file asks for that is accepted but not used (the meshes keep their
  // own: Mesh::warnings).
  std::vector<std::string> warnings;

  size_t triangle_count() const;
  float bounding_diagonal() const;  // of the geometry's bounding box (1 if it has none)
  std::vector<std::string> light_names() const;  // in the lights' order (per-light layers)
};

// The largest radial attenuation factor a light may reach (at its min_distance), and
// the largest value the equation may reach in the scene (ka Ia + the sum of I_l f_att
// (kd + ks)): prepare_scene refuses a scene beyond either, naming the field, so that no
// accepted scene overflows float (an inf, and inf * 0 = NaN). 1e30 leaves float 8
// orders of magnitude: the box filter's sums of up to 64 x 64 samples fit.
inline constexpr double max_shading_value = 1e30;

// The farthest (on any axis) a mesh vertex or a sphere's surface may lie from the camera:
// prepare_scene refuses a scene beyond it, naming the object (scene.cpp says why).
inline constexpr double max_trace_coordinate = 1e12;

// Loads every mesh (OBJ + MTL), applies material overrides and transforms, computes
// normals, and prepares lights. Throws InputError for bad meshes or a sphere under a
// non-uniform scale (which would no longer be a sphere), and light or material
// values beyond max_shading_value.
// `vertex_normals`: always (the default: the scene may then be rendered in any shading
// mode, as sheets, validation and the benchmarks do), or none, for renders that read no
// vertex normals (shade/features.h, needs(), decides which): none are averaged or kept
// (render() refuses a frame that needs them of such a scene).
enum class VertexNormals { always, none };
Scene prepare_scene(SceneDesc desc, VertexNormals vertex_normals = VertexNormals::always);

// The same with the meshes coming from `load_mesh` instead of OBJ files (the
// benchmarks generate theirs in memory); it gets each mesh object's description.
using MeshSource = std::function<Mesh(const ObjectDesc&)>;
Scene prepare_scene(SceneDesc desc, const MeshSource& load_mesh,
                    VertexNormals vertex_normals = VertexNormals::always);

// The scene's lights from their descriptions (positions made relative to its origin,
// checked against max_shading_value with its meshes' materials): prepare_scene's last
// step, and how a prepared scene is given other lights (the library's Scene::with_lights).
void place_lights(Scene& scene, const std::vector<LightDesc>& descs);

}  // namespace shadecast
