// SPDX-License-Identifier: Apache-2.0
// A triangle mesh as the renderer sees it: indexed triangles over vertices that each
// carry one position and one unit normal (what an OpenGL vertex buffer holds), plus a
// material per triangle. The ray caster, the vertex pass and the rasterizer validation
// all read these same buffers.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/padded_vector.h"
#include "scene/material.h"
#include "shadecast/base/vec3.h"

namespace shadecast {

struct Triangle {
  uint32_t v[3];
};

// A texture coordinate (OBJ `vt` u v), as the file gives it: v = 0 at the image's
// bottom row (docs/model.md, "Textures").
struct TexCoord {
  float u = 0, v = 0;
  bool operator==(const TexCoord&) const = default;
};

// The OBJ faces of a mesh with more than three corners, kept as polygons: the lecture
// shades a polygon as one surface (docs/model.md, "Polygons"), while Embree traces the
// triangles the reader cut it into. Empty when every face is a triangle, so a triangle
// mesh pays nothing. Face f's corners are corners[corner_start[f], corner_start[f + 1])
// (vertex indices, in the OBJ's order); a face of three corners is its own triangle.
struct MeshPolygons {
  std::vector<uint32_t> face_of;       // per triangle: the OBJ face (0-based, file order) it came from
  std::vector<uint32_t> corner_start;  // per face, plus one past the end
  std::vector<uint32_t> corners;
  // Derived by prepare_mesh(): each face's unit normal by Newell's method (normals.h),
  // zero for a face with no area.
  std::vector<Vec3> normals;

  bool empty() const { return face_of.empty(); }
  size_t face_count() const { return corner_start.empty() ? 0 : corner_start.size() - 1; }
  uint32_t corner_count(uint32_t f) const { return corner_start[f + 1] - corner_start[f]; }
  const uint32_t* corners_of(uint32_t f) const { return corners.data() + corner_start[f]; }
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
  uint32_t normal_count = 0;    // number of OBJ `vn` entries (info's hint: scene_info.h)
  // Per vertex, its `vt` (0 0 where a corner names none), only where some material in
  // use has a texture map (material_maps): a mesh without maps carries none, and then
  // a vertex is not split by `vt` either.
  std::vector<TexCoord> uvs;

  std::vector<Triangle> triangles;
  std::vector<uint32_t> material_ids;  // per triangle, into `materials`
  // The OBJ smoothing group of each OBJ face (`s N`; 0 for `s off` / `s 0` and for the
  // faces before the first `s` line), where the file has `s` lines; empty otherwise,
  // which is one group (normals.h).
  std::vector<uint32_t> face_groups;
  // The faces the triangles came from, where some face is not a triangle (above).
  MeshPolygons polygons;
  std::vector<Material> materials;
  // Per material, its texture maps, where some material of the mesh has one; empty
  // otherwise (no texture is looked up, no `vt` kept). Their texture indices are into
  // `textures` (each file once), checked readable by the loader.
  std::vector<MaterialMaps> material_maps;
  std::vector<TextureFile> textures;
  // The maps not found under MissingTextures::warn (each file once): rendered without,
  // and recorded in the provenance so a frame made without one is made again.
  std::vector<TextureFile> missing_textures;

  // Derived by prepare_mesh() (normals.h): unit geometric normal per triangle (from the
  // winding, counter-clockwise = front), zero for a zero-area triangle.
  std::vector<Vec3> face_normals;
  // Derived by prepare_mesh() only where `polygons` is not empty and some vertex normal
  // was averaged: the averaged normals with every triangle counted as its own polygon
  // (what `polygons: "triangles"` renders, and what a rasterizer is given). Empty
  // otherwise, meaning "the same as `normals`" (normals.h, vertex_normals()).
  std::vector<Vec3> triangle_normals;
  // Derived by prepare_mesh(): each vertex's material (normals.h, vertex_material_ids),
  // and which entries of `materials` some triangle uses (an MTL file may define more;
  // the feature set reads this instead of scanning the triangles every frame).
  std::vector<uint32_t> vertex_materials;
  std::vector<bool> material_in_use;
  // Derived by prepare_mesh(): some material in use has a texture map (the textured
  // path of the pre-pass and the tile loop, features.h).
  bool textured = false;

  std::vector<std::string> warnings;  // what the loader accepted but wants said

  // The maps of material m (none where the mesh has no maps).
  const MaterialMaps* maps_of(uint32_t m) const {
    return m < material_maps.size() && material_maps[m].any() ? &material_maps[m] : nullptr;
  }
};

}  // namespace shadecast
