// A triangle mesh as the renderer sees it: indexed triangles over vertices that each
// carry one position and one unit normal (what an OpenGL vertex buffer holds), plus a
// material per triangle. The ray caster, the vertex pass and the rasterizer validation
// all read these same buffers.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "shadecast/base/padded_vector.h"
#include "shadecast/scene/material.h"
#include "shadecast/base/vec3.h"

namespace shadecast {

struct Triangle {
  uint32_t v[3];
};

struct Mesh {
  std::string source;  // the OBJ file, for messages
  // The MTL files the loader read for it, in the order read (an image's provenance
  // hashes them with the OBJ: io/provenance.h).
  std::vector<std::string> material_files;

  // One entry per vertex, where a vertex is a distinct OBJ (v, vn, material) triple
  // (all triangles that use a vertex share its material). Padded: Embree reads vertex
  // buffers with 16-byte loads, so the last 12-byte position needs 4 readable bytes
  // after it, in every copy of the mesh too (padded_vector.h).
  PaddedVector<Vec3> positions;
  // Positions are relative to `offset` (double): the loader stores them relative to
  // the OBJ's bounding-box centre so far-from-origin files keep float's precision;
  // apply_transform() makes them relative to the scene's origin instead.
  DVec3 offset{0, 0, 0};
  // Unit vertex normals. A zero entry means "none given" until fill_vertex_normals()
  // replaces it with the lecture's averaged normal.
  std::vector<Vec3> normals;
  // The OBJ `v` index each vertex came from: vertices at the same OBJ position share
  // one averaged normal even when their `vn` differ.
  std::vector<uint32_t> position_id;
  uint32_t position_count = 0;  // number of OBJ `v` entries

  std::vector<Triangle> triangles;
  std::vector<uint32_t> material_ids;  // per triangle, into `materials`
  std::vector<Material> materials;

  // Derived by prepare_mesh() (normals.h): unit geometric normal per triangle (from the
  // winding, counter-clockwise = front), zero for a zero-area triangle.
  std::vector<Vec3> face_normals;
  // Derived by prepare_mesh(): each vertex's material (normals.h, vertex_material_ids),
  // and which entries of `materials` some triangle uses (an MTL file may define more;
  // the feature set reads this instead of scanning the triangles every frame).
  std::vector<uint32_t> vertex_materials;
  std::vector<bool> material_in_use;

  std::vector<std::string> warnings;  // what the loader accepted but wants said
};

}  // namespace shadecast
