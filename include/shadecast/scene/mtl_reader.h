// The strict MTL reader (docs/obj.md): `newmtl`, `Ka`, `Kd`, `Ks` and `Ns` are read,
// every number checked; a malformed or non-finite number, a negative coefficient or a
// coefficient before any `newmtl` is refused with InputError "FILE:LINE: ...".
// Statements the renderer does not use (texture maps, `d`, `Tr`, `illum`, `Ni`, ...)
// are skipped with one warning per kind naming the file and the count.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "shadecast/scene/material.h"

namespace shadecast {

struct NamedMaterial {
  std::string name;
  Material material;
};

// Materials in file order. Defaults where a material leaves a coefficient out are
// tinyobjloader's (Ka = Kd = Ks = 0, Ns = 1; Kd 0.6 where `map_Kd` is given without
// `Kd`), so that files read as they always have. `Kd r` alone means grey (r, r, r), as
// the MTL format says. Warnings are appended to `warnings`.
std::vector<NamedMaterial> parse_mtl(std::string_view text, const std::string& file,
                                     std::vector<std::string>& warnings);

}  // namespace shadecast
