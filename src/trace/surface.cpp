#include "shadecast/trace/surface.h"

#include <vector>

#include "shadecast/shade/scanline.h"

namespace shadecast {

const double* polygon_weights(const SurfaceContext& c, const Mesh& mesh, uint32_t polygon, Vec3 dir) {
  // Per thread, grown to the largest polygon seen: no allocation per hit.
  thread_local std::vector<ScreenPoint> screen;
  thread_local std::vector<double> depth, weights;
  thread_local std::vector<ScanlineCrossing> crossings;
  const uint32_t* corners = mesh.polygons.corners_of(polygon);
  const uint32_t n = mesh.polygons.corner_count(polygon);
  if (screen.size() < n) screen.resize(n), depth.resize(n), weights.resize(n), crossings.resize(n);
  // Projected with x / w, y / w in the camera's frame, in double: pixel coordinates up
  // to a scale and offset per axis, which the rule does not see (scanline.h).
  const Camera& cam = c.camera;
  auto project = [&](DVec3 v, double w) {
    return ScreenPoint{(v.x * cam.right.x + v.y * cam.right.y + v.z * cam.right.z) / w,
                       (v.x * cam.up2.x + v.y * cam.up2.y + v.z * cam.up2.z) / w};
  };
  auto view_depth = [&](DVec3 v) { return v.x * cam.fwd.x + v.y * cam.fwd.y + v.z * cam.fwd.z; };
  for (uint32_t i = 0; i < n; ++i) {
    const DVec3 v = to_double(mesh.positions[corners[i]]) - to_double(cam.eye);
    depth[i] = view_depth(v);
    if (!(depth[i] > 0)) return nullptr;
    screen[i] = project(v, depth[i]);
  }
  const DVec3 d = to_double(dir);
  const double dw = view_depth(d);
  if (!(dw > 0)) return nullptr;
  scanline_weights(screen.data(), n, project(d, dw), weights.data(), crossings.data());
  if (!c.screen_space && !perspective_weights(depth.data(), n, weights.data())) return nullptr;
  return weights.data();
}

}  // namespace shadecast
