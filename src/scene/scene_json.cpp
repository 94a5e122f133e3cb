// SPDX-License-Identifier: Apache-2.0
#include "scene/scene_json.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace shadecast {

std::string json_vec(DVec3 v) { return fmt::format("[{}, {}, {}]", v.x, v.y, v.z); }
std::string json_vec(Vec3 v) { return fmt::format("[{}, {}, {}]", v.x, v.y, v.z); }
std::string json_rgb(Rgb c) { return fmt::format("[{}, {}, {}]", c.r, c.g, c.b); }

std::string camera_json(const CameraDesc& c) {
  return fmt::format(R"({{"position": {}, "look_at": {}, "up": {}, "fov_y": {}, "width": {}, "height": {}}})",
                     json_vec(c.position), json_vec(c.look_at), json_vec(c.up), c.fov_y, c.width, c.height);
}

std::string light_json(const LightDesc& l) {
  std::string keys = fmt::format(R"("type": "{}")", to_string(l.type));
  if (!l.name.empty()) keys += fmt::format(R"(, "name": {})", nlohmann::json(l.name).dump());  // quoted and escaped
  if (l.type != LightType::directional)
    keys += fmt::format(R"(, "position": {}, "attenuation": [{}, {}, {}])", json_vec(l.position), l.attenuation[0],
                        l.attenuation[1], l.attenuation[2]);
  if (l.type != LightType::point) keys += fmt::format(R"(, "direction": {})", json_vec(l.direction));
  if (l.type == LightType::spot) keys += fmt::format(R"(, "cutoff_deg": {}, "exponent": {})", l.cutoff_deg, l.exponent);
  return fmt::format(R"({{{}, "color": {}}})", keys, json_rgb(l.color));
}

std::string lights_json(const std::vector<LightDesc>& lights) {
  std::string out;
  for (const LightDesc& l : lights) out += (out.empty() ? "" : ", ") + light_json(l);
  return "[" + out + "]";
}

}  // namespace shadecast
