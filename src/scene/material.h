// SPDX-License-Identifier: Apache-2.0
// A surface's coefficients in the lecture's illumination model (ka, kd, ks per RGB
// channel, and the specular exponent ns). Taken from the MTL file unless the scene
// overrides it.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "shadecast/base/index.h"
#include "shadecast/base/named_values.h"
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

// A texture map of an MTL statement (`map_Ka`, `map_Kd`, `map_Ks`): its value at the
// surface point multiplies the constant (the MTL standard), docs/model.md "Textures".
// The texture coordinate (u, v) of the point is moved as `-o` and `-s` say,
//   (u', v') = offset + scale * (u, v),
// then looked up with wrap `periodic`, or, with `-clamp on`, clamped to [0, 1].
struct TextureMap {
  uint32_t texture = no_index;  // into Mesh::textures (Scene::textures once prepared); no_index: no map
  bool clamp = false;
  float offset[2] = {0, 0};
  float scale[2] = {1, 1};

  bool present() const { return texture != no_index; }
};

struct MaterialMaps {
  TextureMap ka, kd, ks;
  bool any() const { return ka.present() || kd.present() || ks.present(); }
};

// What a texture file that an MTL names and that cannot be opened does: stop the load
// (the default, naming the MTL file and line), or leave that map out with one warning
// (`--missing-textures warn`: the material's constant alone, for a quick look).
enum class MissingTextures { error, warn };
inline constexpr NamedValue<MissingTextures> missing_textures_names[] = {
    {MissingTextures::error, "error", "stop, naming the MTL file and line"},
    {MissingTextures::warn, "warn", "the material's constant, with a warning"},
};
constexpr ValueTable<MissingTextures> value_table(MissingTextures) { return {"policy", missing_textures_names}; }
// --missing-textures' help, for every front end that offers it.
inline std::string missing_textures_help() { return "A texture file that cannot be read: " + described<MissingTextures>(); }

// A texture file an MTL names, and where (for messages: a missing or unreadable file
// is an error naming the MTL file and line).
struct TextureFile {
  std::string path;  // resolved against the MTL's folder, backslashes read as separators
  std::string mtl;
  size_t line = 0;
  std::string statement;  // "map_Kd"
};

}  // namespace shadecast
