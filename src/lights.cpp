#include "shadecast/lights.h"

#include <cmath>
#include <numbers>

namespace shadecast {

std::vector<Light> prepare_lights(const std::vector<LightDesc>& descs) {
  std::vector<Light> out;
  out.reserve(descs.size());
  for (size_t i = 0; i < descs.size(); ++i) {
    const LightDesc& d = descs[i];
    Light l;
    l.type = d.type;
    l.name = d.name.empty() ? std::to_string(i) : d.name;
    l.color = d.color;
    l.position = d.position;
    if (d.type == LightType::directional) {
      l.to_light = -normalize(d.direction);
    } else {
      l.a0 = d.attenuation[0];
      l.a1 = d.attenuation[1];
      l.a2 = d.attenuation[2];
    }
    if (d.type == LightType::spot) {
      l.axis = normalize(d.direction);
      l.exponent = d.exponent;
      // cutoff 180 means "no cone" (OpenGL's GL_SPOT_CUTOFF): f_ang = 1, a point light.
      l.has_cone = d.cutoff_deg != 180;
      l.cos_cutoff = l.has_cone ? float(std::cos(double(d.cutoff_deg) * std::numbers::pi / 180.0))
                                : -1.0f;
    }
    out.push_back(l);
  }
  return out;
}

}  // namespace shadecast
