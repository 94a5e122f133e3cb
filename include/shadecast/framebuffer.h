// What a frame produces: linear RGBA (A = coverage) and the optional AOV channels of
// the spec. Plain arrays, row 0 at the top.
#pragma once

#include <cstdint>
#include <vector>

#include "shadecast/vec3.h"

namespace shadecast {

// Which AOV channels a render fills (--aov z,n,p,id).
struct AovSet {
  bool z = false;    // Z: hit distance
  bool n = false;    // N.X N.Y N.Z: shading normal after the two-sided flip
  bool p = false;    // P.X P.Y P.Z: hit position
  bool id = false;   // id: primitive index (uint32)

  bool any() const { return z || n || p || id; }
};

struct Framebuffer {
  int width = 0, height = 0;
  std::vector<float> rgba;  // 4 floats per pixel
  AovSet aovs;
  std::vector<float> z;
  std::vector<Vec3> normal;
  std::vector<Vec3> position;
  std::vector<uint32_t> id;

  // Values the AOVs hold where the AOV sample missed: a finite "farther than
  // anything" depth, a zero normal and position, and an id no primitive has.
  static constexpr float miss_depth = 3.40282347e38f;  // FLT_MAX
  static constexpr uint32_t miss_id = 0xFFFFFFFFu;

  Framebuffer(int w, int h, AovSet a);
  size_t pixels() const { return size_t(width) * size_t(height); }
};

}  // namespace shadecast
