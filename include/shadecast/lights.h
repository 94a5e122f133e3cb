// Lights as the shader uses them: the scene's light descriptions turned, once per
// frame, into the constants the equation needs (unit directions, the cosine of the
// spot cutoff), so no pixel normalizes a direction or takes a cosine of its own.
// This follows Filament's LightManager::setSpotLightCone, which does the same.
#pragma once

#include <string>
#include <vector>

#include "shadecast/scene_desc.h"

namespace shadecast {

struct Light {
  LightType type = LightType::point;
  Vec3 position{0, 0, 0};  // point, spot
  Vec3 to_light{0, 0, 1};  // directional: L = -normalize(direction), the same at every P
  Vec3 axis{0, 0, -1};     // spot: V_light = normalize(direction), pointing away from it
  Rgb color{1, 1, 1};      // I_l
  float a0 = 1, a1 = 0, a2 = 0;  // radial attenuation 1 / (a0 + a1 d + a2 d^2)
  bool has_cone = false;   // spot with cutoff_deg != 180
  float cos_cutoff = -1;   // cos(theta)
  float exponent = 0;      // a_l
  std::string name;        // the scene's name, or its index
};

std::vector<Light> prepare_lights(const std::vector<LightDesc>& descs);

}  // namespace shadecast
