// Face normals and the lecture's averaged vertex normals, with their degenerate
// fallbacks. Knows no files and no lighting.
#pragma once

#include "shadecast/mesh.h"

namespace shadecast {

// Unit geometric normal of the triangle (p0, p1, p2), counter-clockwise = front;
// the zero vector for a zero-area triangle (which has no plane).
Vec3 face_normal(Vec3 p0, Vec3 p1, Vec3 p2);

// Fills mesh.face_normals, then every vertex normal left zero by the loader (no `vn`,
// or a `vn` of zero length) with the lecture's averaged normal
//     N_v = sum_i N_i / |sum_i N_i|
// over the unit normals N_i of the faces that share the vertex's OBJ position
// (zero-area faces contribute nothing). Where that sum is zero (faces around the vertex
// cancel) the vertex takes the normal of the first non-degenerate face that uses it,
// and +Z where there is none; documented in docs/model.md.
void prepare_mesh(Mesh& mesh);

}  // namespace shadecast
