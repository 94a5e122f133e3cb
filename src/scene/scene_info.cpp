#include "shadecast/scene/scene_info.h"

#include <fmt/format.h>

#include "shadecast/scene/polygons.h"

namespace shadecast {

std::string describe_scene(const Scene& scene) {
  const RenderSettings& d = scene.settings;
  size_t materials = scene.spheres.size(), vertices = 0;
  for (const Mesh& m : scene.meshes) {
    materials += m.materials.size();
    vertices += m.positions.size();
  }
  size_t point = 0, directional = 0, spot = 0;
  for (const Light& l : scene.lights) {
    point += l.type == LightType::point;
    directional += l.type == LightType::directional;
    spot += l.type == LightType::spot;
  }
  std::string out;
  auto line = [&](std::string_view key, const std::string& value) {
    out += fmt::format("{:<16}{}\n", key, value);
  };
  line("scene", scene.path);
  line("image", fmt::format("{} x {}, supersample {} ({} samples per pixel)", d.camera.width,
                            d.camera.height, d.supersample, d.supersample * d.supersample));
  line("objects", fmt::format("{} ({} meshes, {} exact spheres)", scene.object_count, scene.meshes.size(),
                              scene.spheres.size()));
  line("triangles", fmt::format("{}", scene.triangle_count()));
  line("polygons", fmt::format("{} faces of more than 3 corners, shaded as {}", polygon_count(scene.meshes),
                               d.polygons == PolygonMode::lecture ? "polygons (lecture)" : "their triangles"));
  line("vertices", fmt::format("{}", vertices));
  line("materials", fmt::format("{} defined", materials));
  line("lights", fmt::format("{} ({} point, {} directional, {} spot)", scene.lights.size(), point,
                             directional, spot));
  return out;
}

}  // namespace shadecast
