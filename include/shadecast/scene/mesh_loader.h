// Loads an OBJ (and the MTL files it names) with tinyobjloader into a Mesh.
// - n-gons are triangulated by ear clipping in the polygon's plane (so concave faces
//   come out right), falling back to a fan for self-intersecting ones;
// - each corner keeps its own `vn` index; a vertex is a distinct (v, vn, material);
// - per-face materials (Ka, Kd, Ks, Ns), OpenGL's default material where none is named;
// - errors (a parse failure, an index out of range, a negative or non-finite
//   coefficient, no triangles at all) throw InputError naming the file and, where
//   there is one, the line; a missing MTL file or a material name no MTL defines is a
//   warning (Mesh::warnings) and those faces get the default material.
#pragma once

#include <string>

#include "shadecast/scene/mesh.h"

namespace shadecast {

Mesh load_obj(const std::string& path);

// The same from text in memory (tests, fuzzing). The MTL text is given directly and is
// read where the OBJ has an `mtllib` line (whatever file that line names).
Mesh parse_obj(const std::string& obj_text, const std::string& mtl_text,
               const std::string& name);

}  // namespace shadecast
