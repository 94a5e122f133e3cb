#include "shadecast/trace/framebuffer.h"

namespace shadecast {


Framebuffer::Framebuffer(int w, int h, AovSet a, const std::vector<std::string>& names)
    : width(w), height(h), full_width(w), full_height(h), aovs(a), layer_set(shadecast::layer_set(a, names.size())) {
  const size_t n = pixels();
  layers.assign(n * layer_set.count(), Rgb{});
  if (a.lights)
    light_names = names;
  rgba.assign(4 * n, 0.0f);
  if (a.z) z.assign(n, miss_depth);
  if (a.n) normal.assign(n, Vec3{0, 0, 0});
  if (a.p) position.assign(n, Vec3{0, 0, 0});
  if (a.id) id.assign(n, miss_id);
  if (a.face) face.assign(n, miss_id);
  if (a.uv) uv.assign(2 * n, 0.0f);
}

}  // namespace shadecast
