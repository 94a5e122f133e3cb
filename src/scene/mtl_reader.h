// SPDX-License-Identifier: Apache-2.0
// The strict MTL reader (docs/obj.md): `newmtl`, `Ka`, `Kd`, `Ks` and `Ns` are read,
// every number checked; a malformed or non-finite number, a negative coefficient or a
// coefficient before any `newmtl` is refused with InputError "FILE:LINE: ...".
// `map_Ka`, `map_Kd` and `map_Ks` are read with their options `-clamp on|off`, `-o u
// [v [w]]` and `-s u [v [w]]` (the other options of the MTL standard are read and
// warned unused); the file name is the rest of the line (spaces kept, one pair of
// quotes removed, backslashes read as separators), resolved against the MTL's folder.
// Statements the renderer does not use (other maps, `d`, `Tr`, `illum`, `Ni`, ...)
// are skipped with one warning per kind naming the file and the count.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "scene/material.h"

namespace shadecast {

// The largest |value| of a texture coordinate (`vt`) and of a map's `-o` and `-s`, checked
// after rounding to float as the positions are (1e37): the lookup's o + s * u then stays
// within 1e18 + 1e36, inside float's 3.4e38, so no map or `vt` reaches the non-finite guard.
inline constexpr double max_texture_coordinate = 1e18;

struct NamedMaterial {
  std::string name;
  Material material;
  MaterialMaps maps;  // texture indices into the `textures` parse_mtl appended to
  size_t line = 0;    // of its `newmtl`
};

// Materials in file order. Defaults where a material leaves a coefficient out are
// tinyobjloader's (Ka = Kd = Ks = 0, Ns = 1; Kd 0.6 where `map_Kd` is given without
// `Kd`), so that files read as they always have. `Kd r` alone means grey (r, r, r), as
// the MTL format says. Warnings are appended to `warnings`: among them, once per file,
// a name defined again (the first definition is used, as tinyobjloader does) and a map
// statement given again in one material (the last one is used, as tinyobjloader does).
// Each map's file is appended to `textures` (one entry per statement), which the maps'
// indices refer to.
std::vector<NamedMaterial> parse_mtl(std::string_view text, const std::string& file,
                                     std::vector<std::string>& warnings, std::vector<TextureFile>& textures);
std::vector<NamedMaterial> parse_mtl(std::string_view text, const std::string& file,
                                     std::vector<std::string>& warnings);

// The path an MTL's map statement names: backslashes as separators, relative to the
// MTL's folder.
std::string texture_path(const std::string& mtl_file, const std::string& name);

}  // namespace shadecast
