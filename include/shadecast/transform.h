// An object's transform, p' = translate + R(axis, angle) * (scale * p), applied to a
// mesh's positions and, by the inverse transpose R * scale^-1, to its normals.
#pragma once

#include "shadecast/mesh.h"
#include "shadecast/scene_desc.h"

namespace shadecast {

struct Transform {
  float m[3][3];  // R * S
  float n[3][3];  // inverse transpose of m: R * S^-1
  Vec3 translate;
  bool mirrors;   // det < 0: triangle winding must be reversed to keep front faces front

  static Transform from(const TransformDesc& d);
  Vec3 point(Vec3 p) const;
  Vec3 normal(Vec3 n) const;  // unit result; zero stays zero
};

// Transforms the mesh in place (a no-op for the identity). A mirroring transform
// reverses every triangle's winding so the geometric normal stays on the side the
// transformed vertex normals point to.
void apply_transform(const TransformDesc& desc, Mesh& mesh);

}  // namespace shadecast
