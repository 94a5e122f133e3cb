// A surface's coefficients in the lecture's illumination model (ka, kd, ks per RGB
// channel, and the specular exponent ns). Taken from the MTL file unless the scene
// overrides it.
#pragma once

#include "shadecast/base/vec3.h"

namespace shadecast {

// Default-constructed, it is OpenGL's fixed-function default material (glMaterial:
// ambient 0.2, diffuse 0.8, specular 0, shininess 0), which the spec says to follow
// where it is silent. Faces whose OBJ names no material get it; documented in
// docs/scene-format.md.
struct Material {
  Rgb ka{0.2f, 0.2f, 0.2f};
  Rgb kd{0.8f, 0.8f, 0.8f};
  Rgb ks{0, 0, 0};
  float ns = 0;
};

}  // namespace shadecast
