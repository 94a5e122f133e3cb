#include "shadecast/framebuffer.h"

namespace shadecast {

Framebuffer::Framebuffer(int w, int h, AovSet a) : width(w), height(h), aovs(a) {
  const size_t n = pixels();
  rgba.assign(4 * n, 0.0f);
  if (a.z) z.assign(n, miss_depth);
  if (a.n) normal.assign(n, Vec3{0, 0, 0});
  if (a.p) position.assign(n, Vec3{0, 0, 0});
  if (a.id) id.assign(n, miss_id);
}

}  // namespace shadecast
