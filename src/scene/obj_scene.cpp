// SPDX-License-Identifier: Apache-2.0
#include "scene/obj_scene.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "scene/mesh_loader.h"
#include "scene/scene_json.h"

namespace shadecast {

bool is_obj_path(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".obj";
}

SceneDesc obj_scene_desc(const std::string& obj_path, DVec3 lo, DVec3 hi) {
  using R = ObjSceneRule;
  SceneDesc d;
  d.path = obj_path;
  const DVec3 centre{(lo.x + hi.x) / 2, (lo.y + hi.y) / 2, (lo.z + hi.z) / 2};
  double radius = std::hypot(hi.x - lo.x, hi.y - lo.y, hi.z - lo.z) / 2;
  if (!(radius > 0)) radius = 1;  // one point (or none): a unit sphere around it
  const double half_y = double(R::fov_y) / 2 * std::numbers::pi / 180;
  const double half_x = std::atan(std::tan(half_y) * R::width / R::height);
  const double distance = radius / std::sin(std::min(half_x, half_y));
  CameraDesc& c = d.settings.camera;
  c.position = {centre.x, centre.y, centre.z + distance};
  c.look_at = centre;
  c.up = {0, 1, 0};
  c.fov_y = R::fov_y;
  c.width = R::width;
  c.height = R::height;
  d.ambient = R::ambient;
  ObjectDesc o;
  o.mesh_path = obj_path;
  o.field = "objects[0]";
  d.objects.push_back(o);
  LightDesc key, fill;
  key.type = fill.type = LightType::directional;
  key.name = "key";
  key.color = R::key_color;
  key.direction = R::key_direction;
  fill.name = "fill";
  fill.color = R::fill_color;
  fill.direction = R::fill_direction;
  d.lights = {key, fill};
  return d;
}

ObjScene obj_scene(const std::string& obj_path, const ObjOptions& options) {
  auto mesh = std::make_shared<Mesh>(load_obj(obj_path, options));
  DVec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (const Vec3& p : mesh->positions) {
    const DVec3 q = mesh->offset + to_double(p);
    lo = {std::min(lo.x, q.x), std::min(lo.y, q.y), std::min(lo.z, q.z)};
    hi = {std::max(hi.x, q.x), std::max(hi.y, q.y), std::max(hi.z, q.z)};
  }
  // Read once: the source hands this mesh to prepare_scene, which asks for it once.
  return {obj_scene_desc(obj_path, lo, hi), [mesh](const ObjectDesc&) { return std::move(*mesh); }};
}

std::string obj_scene_json(const SceneDesc& d, const std::string& scene_dir) {
  std::string objects, lights;
  namespace fs = std::filesystem;
  for (const ObjectDesc& o : d.objects) {
    std::error_code ec;
    const fs::path rel = fs::relative(fs::absolute(o.mesh_path), fs::absolute(scene_dir.empty() ? "." : scene_dir), ec);
    const std::string mesh = nlohmann::json(ec ? o.mesh_path : rel.string()).dump();  // quoted and escaped
    objects += fmt::format("{}\n    {{\"mesh\": {}}}", objects.empty() ? "" : ",", mesh);
  }
  for (const LightDesc& l : d.lights) lights += fmt::format("{}\n    {}", lights.empty() ? "" : ",", light_json(l));
  return fmt::format(R"({{
  "camera": {},
  "ambient": {},
  "objects": [{}
  ],
  "lights": [{}
  ]
}}
)",
                     camera_json(d.settings.camera), json_rgb(d.ambient), objects, lights);
}

}  // namespace shadecast
