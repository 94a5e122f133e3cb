// SPDX-License-Identifier: Apache-2.0
#include "scene/scene.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include <fmt/format.h>

#include "shadecast/base/error.h"
#include "scene/mesh_loader.h"
#include "scene/normals.h"
#include "scene/polygons.h"
#include "scene/transform.h"
#include "scene/texture_plugin.h"
#include "scene/texture_sampler.h"

namespace shadecast {

size_t Scene::triangle_count() const {
  size_t n = 0;
  for (const Mesh& m : meshes) n += m.triangles.size();
  return n;
}

float Scene::bounding_diagonal() const {
  Vec3 lo{FLT_MAX, FLT_MAX, FLT_MAX}, hi{-FLT_MAX, -FLT_MAX, -FLT_MAX};
  auto grow = [&](Vec3 p, float r) {
    lo = {std::fmin(lo.x, p.x - r), std::fmin(lo.y, p.y - r), std::fmin(lo.z, p.z - r)};
    hi = {std::fmax(hi.x, p.x + r), std::fmax(hi.y, p.y + r), std::fmax(hi.z, p.z + r)};
  };
  for (const Mesh& m : meshes)
    for (const Vec3& p : m.positions) grow(p, 0);
  for (const Sphere& s : spheres) grow(s.center, s.radius);
  const float d = lo.x <= hi.x ? length(hi - lo) : 0.0f;
  return d > 0 && std::isfinite(d) ? d : 1.0f;
}

std::vector<std::string> Scene::light_names() const {
  std::vector<std::string> names;
  for (const Light& l : lights) names.push_back(l.name);
  return names;
}

namespace {

// 1 / (a0 + a1 d + a2 d^2) is largest at the clamped distance d = min_distance. With
// coefficients so small that this peak nears float's range, the shader's factor is inf, and inf * 0 (an unlit side, outside a spot's cone) NaN:
// a wrong image. Refused here, once, in double, where the scene's size (and so
// min_distance) is known; the per-pixel formula stays as it is.
double max_channel(Rgb c) { return std::max({double(c.r), double(c.g), double(c.b)}); }

// The largest channel of each coefficient of material i of `m`, in double, times the
// largest texel of its map (no filter returns more: texture_sampler.h's max_texel).
struct Peaks {
  double ka, kd, ks;
};
Peaks brightest_mapped(const Scene& scene, const Mesh& m, uint32_t i) {
  const Material& mat = m.materials[i];
  const MaterialMaps* maps = m.maps_of(i);
  auto peak = [&](const TextureMap& map) {
    return maps && scene.texture_sampler && map.present() ? double(scene.texture_sampler->max_texel(map.texture)) : 1.0;
  };
  const TextureMap none;
  return {max_channel(mat.ka) * peak(maps ? maps->ka : none), max_channel(mat.kd) * peak(maps ? maps->kd : none),
          max_channel(mat.ks) * peak(maps ? maps->ks : none)};
}

void check_shading_range(const Scene& scene, const std::string& path) {
  const std::vector<Light>& lights = scene.lights;
  // The brightest value the equation can reach (N.L, the specular and spot powers are
  // at most 1): ambient ka Ia plus each light's peak I_l f_att (kd + ks), with the
  // largest coefficients any material has. Beyond max_shading_value a product
  // overflows float (or nearly: the box filter sums up to 64 x 64 samples), and an
  // inf times a 0 elsewhere is NaN; both refused here rather than stored as 0.
  double ka = 0, kds = 0;
  auto grow = [&](Peaks p) {
    ka = std::max(ka, p.ka);
    kds = std::max(kds, p.kd + p.ks);
  };
  for (const Mesh& m : scene.meshes)
    for (uint32_t i = 0; i < m.materials.size(); ++i) grow(brightest_mapped(scene, m, i));
  for (const Sphere& s : scene.spheres) grow({max_channel(s.material.ka), max_channel(s.material.kd), max_channel(s.material.ks)});
  double brightest = ka * max_channel(scene.ambient);
  for (size_t i = 0; i < lights.size(); ++i) {
    const Light& l = lights[i];
    const double d = l.min_distance;
    const double peak =
        l.type == LightType::directional ? 1.0 : 1.0 / (double(l.a0) + d * (double(l.a1) + d * double(l.a2)));
    brightest += peak * max_channel(l.color) * kds;
    if (l.type == LightType::directional) continue;
    if (!(peak <= max_shading_value))
      throw InputError(fmt::format(
          "{}: lights[{}].attenuation: 1/(a0 + a1 d + a2 d^2) reaches {:.3g} at the nearest distance d = {:.3g} "
          "(1e-6 of the scene's size), beyond the {:.0e} that float shading can carry; give larger coefficients",
          path, i, peak, d, max_shading_value));
  }
  if (!(brightest <= max_shading_value))
    throw InputError(fmt::format(
        "{}: lights: the brightest value the equation can reach, ka Ia + sum of I_l f_att (kd + ks), is {:.3g}, "
        "beyond the {:.0e} that float shading can carry (light colours, material coefficients or their maps' texels too large)",
        path, brightest, max_shading_value));
}

// Moves mesh.textures into the scene's list (each path once) and points the mesh's
// maps at the scene's entries.
void gather_textures(std::vector<TextureFile>& textures, Mesh& mesh) {
  std::vector<uint32_t> global(mesh.textures.size());
  for (size_t i = 0; i < mesh.textures.size(); ++i) {
    size_t g = 0;
    while (g < textures.size() && textures[g].path != mesh.textures[i].path) ++g;
    if (g == textures.size()) textures.push_back(mesh.textures[i]);
    global[i] = uint32_t(g);
  }
  for (MaterialMaps& maps : mesh.material_maps)
    for (TextureMap* map : {&maps.ka, &maps.kd, &maps.ks})
      if (map->present()) map->texture = global[map->texture];
  mesh.textures.clear();
}

// The farthest a surface may lie from the camera (the origin of every ray). Embree's
// ray-triangle test multiplies three lengths (an edge cross product dotted with a
// vertex), so beyond about 7e12 a product overflows float: at 1e13 every covered pixel
// came out NaN, from 1e18 nothing was hit, silently. 1e12 keeps that product at 1e36,
// two orders of magnitude inside float.
double farthest_coordinate(const Mesh& m) {
  float far = 0;
  for (const Vec3& p : m.positions) far = std::fmax(far, std::fmax(std::fabs(p.x), std::fmax(std::fabs(p.y), std::fabs(p.z))));
  return std::isfinite(far) ? double(far) : HUGE_VAL;
}

void check_trace_range(double far, const std::string& path, const std::string& field) {
  if (far <= max_trace_coordinate) return;
  throw InputError(fmt::format("{}: {}: a surface lies {:.3g} from the camera (on one axis), beyond the {:.0e} that "
                               "float ray tracing represents; scale the scene down or move the camera nearer",
                               path, field, far, max_trace_coordinate));
}

}  // namespace

void place_lights(Scene& scene, const std::vector<LightDesc>& descs) {
  std::vector<LightDesc> lights = descs;
  for (LightDesc& l : lights) l.position = l.position - scene.origin;
  for (size_t i = 0; i < lights.size(); ++i)
    // The spec: "180 means no cone: f_ang = 1, a point light" (OpenGL's GL_SPOT_CUTOFF
    // 180 too), so its exponent has nothing to act on; said, since 179.9999 uses it.
    if (lights[i].type == LightType::spot && lights[i].cutoff_deg == 180 && lights[i].exponent != 0)
      scene.warnings.push_back(fmt::format("lights[{}]: exponent {:g} is not used: cutoff_deg 180 means no cone, "
                                           "f_ang = 1 (a point light; docs/spec.md, section 2)",
                                           i, lights[i].exponent));
  scene.lights = prepare_lights(lights, scene.bounding_diagonal());
  check_shading_range(scene, scene.path);
}

Scene prepare_scene(SceneDesc desc, VertexNormals vertex_normals) {
  ObjOptions options;
  options.missing_textures = desc.missing_textures;
  return prepare_scene(std::move(desc), [options](const ObjectDesc& o) { return load_obj(o.mesh_path, options); },
                       vertex_normals);
}

Scene prepare_scene(SceneDesc desc, const MeshSource& load_mesh, VertexNormals vertex_normals) {
  const bool normals = vertex_normals == VertexNormals::always;
  Scene scene;
  scene.path = desc.path;
  scene.origin = desc.settings.camera.position;
  scene.settings = desc.settings;
  scene.ambient = desc.ambient;
  scene.background = desc.background;
  scene.object_count = desc.objects.size();
  for (const ObjectDesc& o : desc.objects) {
    if (o.kind == ObjectDesc::Kind::mesh) {
      Mesh mesh = load_mesh(o);
      if (o.material) {
        // An override replaces every material of the mesh, and its maps: said, since the
        // MTL's maps are what the file asks for (issue 33, family 4).
        if (!mesh.textures.empty())
          mesh.warnings.push_back(fmt::format("{}: {}.material replaces the materials of {} and drops their {} texture "
                                              "map{} ({}); leave `material` out to render them",
                                              desc.path, o.field, mesh.source, mesh.textures.size(),
                                              mesh.textures.size() == 1 ? "" : "s", mesh.textures.front().path));
        mesh.materials.assign(1, *o.material);
        std::fill(mesh.material_ids.begin(), mesh.material_ids.end(), 0u);
        // ... and its maps: the override's coefficients are constants.
        mesh.material_maps.clear();
        mesh.textures.clear();
        mesh.missing_textures.clear();
        mesh.uvs.clear();
      }
      apply_transform(o.transform, mesh, scene.origin);
      check_trace_range(farthest_coordinate(mesh), desc.path, o.field);
      prepare_mesh(mesh, normals, desc.normals);
      if (auto crossing = self_crossing_warning(mesh)) mesh.warnings.push_back(mesh.source + ": " + *crossing);
      scene.meshes.push_back(std::move(mesh));
    } else {
      const TransformDesc& t = o.transform;
      const float s = std::fabs(t.scale.x);
      if (std::fabs(t.scale.y) != s || std::fabs(t.scale.z) != s)
        throw InputError(fmt::format("{}: {}.transform.scale: a sphere needs a uniform scale",
                                     desc.path, o.field));
      const Transform tf = Transform::from(t);
      const DVec3 centre = tf.point(o.center) - scene.origin;
      check_trace_range(std::max({std::fabs(centre.x), std::fabs(centre.y), std::fabs(centre.z)}) + double(o.radius) * s,
                        desc.path, o.field);
      scene.spheres.push_back({to_float(centre), o.radius * s, o.material.value_or(Material{})});
    }
  }
  Mesh* first_textured = nullptr;
  for (Mesh& m : scene.meshes) {
    if (!m.textures.empty() && !first_textured) first_textured = &m;
    gather_textures(scene.textures, m);
    for (TextureFile& t : m.missing_textures)
      if (std::none_of(scene.missing_textures.begin(), scene.missing_textures.end(),
                       [&](const TextureFile& s) { return s.path == t.path; }))
        scene.missing_textures.push_back(std::move(t));
    m.missing_textures.clear();
  }
  if (first_textured)
    scene.texture_sampler = open_textures(scene.textures, desc.missing_textures, first_textured->warnings);
  place_lights(scene, desc.lights);
  return scene;
}

}  // namespace shadecast
