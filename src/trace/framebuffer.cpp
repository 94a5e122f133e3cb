// SPDX-License-Identifier: Apache-2.0
#include "shadecast/trace/framebuffer.h"

#include <algorithm>

#include "scene/thp_buffer.h"

namespace shadecast {
namespace {

// `v` as n copies of `value`, its memory advised for huge pages and faulted in on the
// caller's arena first (scene/thp_buffer.h): a 1080p frame's 33 MB of RGBA were 8,000
// serial faults of 4 KiB pages here, a quarter of a 1M-triangle render's faults
// (bench/RESULTS.md, issue 34 item 4).
template <class Vector, class T>
void filled(Vector& v, size_t n, const T& value) {
  obj::resize_recycled(v, n);
  std::fill(v.begin(), v.end(), value);
}

}  // namespace

Framebuffer::Framebuffer(int w, int h, AovSet a, const std::vector<std::string>& names)
    : width(w), height(h), full_width(w), full_height(h), aovs(a), layer_set(shadecast::layer_set(a, names.size())) {
  const size_t n = pixels();
  filled(layers, n * layer_set.count(), Rgb{});
  if (a.lights) light_names = names;
  filled(rgba, 4 * n, 0.0f);
  if (a.z) filled(z, n, miss_depth);
  if (a.n) filled(normal, n, Vec3{0, 0, 0});
  if (a.p) filled(position, n, Vec3{0, 0, 0});
  if (a.id) filled(id, n, miss_id);
  if (a.face) filled(face, n, miss_id);
  if (a.uv) filled(uv, 2 * n, 0.0f);
}

size_t Framebuffer::bytes_for(int w, int h, AovSet a, size_t light_count) {
  size_t per_pixel = 4 * sizeof(float) + shadecast::layer_set(a, light_count).count() * sizeof(Rgb);
  for (const AovInfo& info : aov_table)
    if (info.kind == AovKind::sampled && a.*info.flag) per_pixel += info.bytes_per_pixel();
  return size_t(w) * size_t(h) * per_pixel;
}

const void* Framebuffer::sampled_words(const AovInfo& info) const {
  static_assert(sizeof(Vec3) == 3 * sizeof(float) && sizeof(float) == sizeof(uint32_t));
  if (info.kind != AovKind::sampled || !(aovs.*info.flag)) return nullptr;  // (an empty frame's may be null too)
  if (info.flag == &AovSet::z) return z.data();
  if (info.flag == &AovSet::n) return normal.data();
  if (info.flag == &AovSet::p) return position.data();
  if (info.flag == &AovSet::id) return id.data();
  if (info.flag == &AovSet::face) return face.data();
  if (info.flag == &AovSet::uv) return uv.data();
  return nullptr;
}

}  // namespace shadecast
