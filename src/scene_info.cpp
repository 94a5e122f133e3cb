#include "shadecast/scene_info.h"

#include <fmt/format.h>

namespace shadecast {

std::string describe_scene(const Scene& scene) {
  const SceneDesc& d = scene.desc;
  size_t materials = scene.spheres.size(), vertices = 0;
  bool any_specular = false;
  auto note = [&](const Material& m) { any_specular = any_specular || m.ks.r > 0 || m.ks.g > 0 || m.ks.b > 0; };
  for (const Mesh& m : scene.meshes) {
    materials += m.materials.size();
    vertices += m.positions.size();
    for (const Material& mat : m.materials) note(mat);
  }
  for (const Sphere& s : scene.spheres) note(s.material);
  size_t point = 0, directional = 0, spot = 0, cones = 0;
  bool radial = false;
  for (const Light& l : scene.lights) {
    point += l.type == LightType::point;
    directional += l.type == LightType::directional;
    spot += l.type == LightType::spot;
    cones += l.type == LightType::spot && l.has_cone;
    radial = radial || (l.type != LightType::directional && !(l.a0 == 1 && l.a1 == 0 && l.a2 == 0));
  }
  std::string out;
  auto line = [&](std::string_view key, const std::string& value) {
    out += fmt::format("{:<16}{}\n", key, value);
  };
  line("scene", d.path);
  line("image", fmt::format("{} x {}, supersample {} ({} samples per pixel)", d.camera.width,
                            d.camera.height, d.supersample, d.supersample * d.supersample));
  line("objects", fmt::format("{} ({} meshes, {} exact spheres)", d.objects.size(), scene.meshes.size(),
                              scene.spheres.size()));
  line("triangles", fmt::format("{}", scene.triangle_count()));
  line("vertices", fmt::format("{}", vertices));
  line("materials", fmt::format("{}", materials));
  line("lights", fmt::format("{} ({} point, {} directional, {} spot)", scene.lights.size(), point,
                             directional, spot));
  line("shading", to_string(d.shading));
  line("specular", to_string(d.specular_model));
  line("interpolation", to_string(d.interpolation));
  line("two-sided", d.two_sided ? "yes" : "no");
  line("uses", fmt::format("radial attenuation: {}; spot cones: {}; specular (ks > 0): {}",
                           radial ? "yes" : "no", cones, any_specular ? "yes" : "no"));
  return out;
}

}  // namespace shadecast
