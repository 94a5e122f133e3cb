// SPDX-License-Identifier: Apache-2.0
#include "scene/scene_info.h"

#include <fmt/format.h>

#include "scene/polygons.h"

namespace shadecast {

SceneCounts count_scene(const Scene& scene) {
  SceneCounts c;
  c.objects = scene.object_count;
  c.meshes = scene.meshes.size();
  c.spheres = scene.spheres.size();
  c.triangles = scene.triangle_count();
  c.polygons = polygon_count(scene.meshes);
  c.materials = scene.spheres.size();
  for (const Mesh& m : scene.meshes) {
    c.materials += m.materials.size();
    c.vertices += m.positions.size();
  }
  c.lights = scene.lights.size();
  for (const Light& l : scene.lights) {
    c.point += l.type == LightType::point;
    c.directional += l.type == LightType::directional;
    c.spot += l.type == LightType::spot;
  }
  return c;
}

std::vector<std::string> loader_warnings(const Scene& scene) {
  std::vector<std::string> out;
  for (const std::string& w : scene.warnings) out.push_back(scene.path + ": " + w);
  for (const Mesh& m : scene.meshes) out.insert(out.end(), m.warnings.begin(), m.warnings.end());
  return out;
}

std::vector<std::string> smoothing_hints(const Scene& scene, const NormalsRule& rule) {
  std::vector<std::string> out;
  if (rule.kind != NormalsRule::Kind::obj && rule.kind != NormalsRule::Kind::all) return out;
  for (const Mesh& m : scene.meshes)
    if (m.normal_count == 0 && m.face_groups.empty() && !m.triangles.empty())
      out.push_back(fmt::format("{}: no smoothing groups and no normals: Gouraud and Phong average across every edge "
                                "(--normals DEGREES keeps edges)",
                                m.source));
  return out;
}

std::string describe_scene(const Scene& scene) {
  const RenderSettings& d = scene.settings;
  const SceneCounts c = count_scene(scene);
  std::string out;
  auto line = [&](std::string_view key, const std::string& value) {
    out += fmt::format("{:<16}{}\n", key, value);
  };
  line("scene", scene.path);
  line("image", fmt::format("{} x {}, supersample {} ({} samples per pixel)", d.camera.width,
                            d.camera.height, d.supersample, d.supersample * d.supersample));
  line("objects", fmt::format("{} ({} meshes, {} exact spheres)", c.objects, c.meshes, c.spheres));
  line("triangles", fmt::format("{}", c.triangles));
  line("polygons", fmt::format("{} faces of more than 3 corners, shaded as {}", c.polygons,
                               d.polygons == PolygonMode::lecture ? "polygons (lecture)" : "their triangles"));
  line("vertices", fmt::format("{}", c.vertices));
  line("materials", fmt::format("{} defined", c.materials));
  line("lights", fmt::format("{} ({} point, {} directional, {} spot)", c.lights, c.point, c.directional, c.spot));
  return out;
}

}  // namespace shadecast
