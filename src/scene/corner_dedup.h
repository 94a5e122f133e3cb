// SPDX-License-Identifier: Apache-2.0
// Phase 4 of the OBJ reader: face corners deduplicated into the mesh's vertices
// (first-seen numbering, as tinyobjloader numbers them) and the faces triangulated.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include <tbb/task_arena.h>

#include "scene/mesh.h"
#include "scene/obj_chunk.h"
#include "scene/obj_phases.h"
#include "scene/thp_buffer.h"

namespace shadecast::obj {

// A vertex is a distinct (v, vn, material) triple, as in an OpenGL vertex buffer drawn
// per material: Gouraud's vertex intensity depends on the material, so a vertex on a
// material boundary is two vertices. With texture maps, a vertex of a textured material
// is a distinct (v, vn, vt, material): its texture coordinate is the corner's. The
// vertices of one range of OBJ positions are found through a chain per position:
// first_of[v] is one more than the first vertex made from position v (0: none, so a
// fresh mapping needs no filling), next_of[i] one more than the next vertex with vertex
// i's position (numbers local to the range). A chain holds its first `chain_most`
// vertices; the rest are hashed (300k faces sharing vertex 1, each with its own `vn`,
// walked a 300k chain: 107 s). Where no corner can differ by material or `vt` (`keyed`
// false: no `usemtl`, no map), a vertex keeps its `vn` alone.
class VertexChains {
 public:
  VertexChains(bool big, bool keyed) : keyed_(keyed) {
    for (ThpBuffer<uint32_t>* b : {&next_of_, &normal_of_, &material_of_, &coord_of_}) b->use_huge_pages(big);
  }
  // The range-local vertex of corner (v, vn, material, vt); `fresh` where it is new.
  // `first_of` is indexed by position; this range's entries only.
  uint32_t find(uint32_t* first_of, uint32_t v, uint32_t vn, uint32_t material, uint32_t vt, bool& fresh) {
    uint32_t* link = &first_of[v];
    size_t walked = 0;
    fresh = false;
    for (; *link != 0 && walked < chain_most; link = &next_of_[*link - 1], ++walked) {
      const uint32_t i = *link - 1;
      if (normal_of_[i] == vn && (!keyed_ || (material_of_[i] == material && coord_of_[i] == vt))) return i;
    }
    const uint32_t id = uint32_t(next_of_.size());
    if (walked < chain_most)
      *link = id + 1;
    else if (const auto [it, made] = overflow_.try_emplace(CornerKey{v, vn, material, vt}, id); !made)
      return it->second;
    fresh = true;
    next_of_.push_back(0);
    normal_of_.push_back(vn);
    if (keyed_) {
      material_of_.push_back(material);
      coord_of_.push_back(vt);
    }
    return id;
  }
  size_t size() const { return next_of_.size(); }
  // Once every corner is found: the links, no longer read, as room for a number per vertex.
  uint32_t* numbers() { return next_of_.data(); }

 private:
  static constexpr size_t chain_most = 16;
  struct CornerKey {
    uint32_t v, vn, material, vt;
    bool operator==(const CornerKey&) const = default;
  };
  struct CornerHash {
    size_t operator()(const CornerKey& k) const {
      return size_t(((uint64_t(k.v) << 32 | k.vn) ^ (uint64_t(k.material) << 16) ^ (uint64_t(k.vt) << 40)) *
                        0x9E3779B97F4A7C15ull >>
                    7);
    }
  };
  const bool keyed_;
  ThpBuffer<uint32_t> next_of_, normal_of_, material_of_, coord_of_;
  std::unordered_map<CornerKey, uint32_t, CornerHash> overflow_;
};

// 4. Vertices and triangles: each face's material and smoothing group from the events
// before it, its corners as vertices, its triangles. Parallel, with the numbering of one
// pass in file order (corner_dedup.cpp). Returns whether some face has the default material.
bool build_faces(const std::vector<Chunk>& chunks, const std::vector<std::vector<uint32_t>>& event_material,
                 uint32_t default_id, const Coordinates& coordinates, bool big, tbb::task_arena& arena, Mesh& mesh);

}  // namespace shadecast::obj
