#include "shadecast/trace/camera.h"

#include <cmath>
#include <numbers>

namespace shadecast {

Camera Camera::from(const CameraDesc& d, DVec3 origin) {
  Camera c;
  c.eye = to_float(d.position - origin);
  c.fwd = normalize(to_float(d.look_at - d.position));
  c.right = normalize(cross(c.fwd, d.up));
  c.up2 = cross(c.right, c.fwd);
  c.tan_half_fov = float(std::tan(double(d.fov_y) * std::numbers::pi / 360.0));
  c.width = d.width;
  c.height = d.height;
  return c;
}

}  // namespace shadecast
