// SPDX-License-Identifier: Apache-2.0
// Phases 1-3 of the OBJ reader (obj_reader.cpp): the chunks parsed, their indices made
// global and checked, the materials loaded and resolved, the skipped statements warned,
// the coordinates made.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_arena.h>

#include "scene/mesh.h"
#include "scene/mtl_reader.h"
#include "scene/obj_chunk.h"
#include "scene/obj_reader.h"

namespace shadecast::obj {

std::vector<Chunk> parse_chunks(std::string_view text, size_t chunk_bytes, tbb::task_arena& arena,
                                tbb::enumerable_thread_specific<ThreadStore>& stores, const ChunkDone& chunk_done,
                                const std::string& file);
std::vector<Ranges> prefix_counts(const std::vector<Chunk>& chunks, const std::string& file);
void check_index_ranges(const std::vector<Chunk>& chunks, const std::vector<Ranges>& ranges, const std::string& file);
void resolve_relative_indices(std::vector<Chunk>& chunks, const std::vector<Ranges>& ranges, tbb::task_arena& arena);
std::vector<NamedMaterial> load_material_libraries(const std::vector<Chunk>& chunks, const std::string& file,
                                                   const MtlLookup& mtl, const ObjOptions& options, Mesh& mesh);
std::vector<std::vector<uint32_t>> resolve_usemtl(const std::vector<Chunk>& chunks,
                                                  const std::vector<NamedMaterial>& named, uint32_t default_id,
                                                  const std::string& file, std::vector<std::string>& warnings);
void warn_skipped(std::vector<Chunk>& chunks, bool any_maps, const std::string& file,
                  std::vector<std::string>& warnings);
void warn_faces_without_coordinates(const std::vector<Chunk>& chunks,
                                    const std::vector<std::vector<uint32_t>>& event_material, uint32_t default_id,
                                    const std::vector<NamedMaterial>& named, const std::string& file,
                                    std::vector<std::string>& warnings);

// Which chunk holds global index i of one kind (`v`, `vn` or `vt`): a table per 4096
// indices names the first chunk that block reaches, and a step past the chunks that end
// before i finds the one (O(1): a block meets few chunk ends).
class ChunkOfIndex {
 public:
  ChunkOfIndex() = default;
  ChunkOfIndex(const std::vector<Ranges>& ranges, Kind kind);
  size_t operator()(uint32_t i) const {
    size_t c = block_first_[i >> block_bits];
    while (i >= end_[c]) ++c;
    return c;
  }
  uint32_t start(size_t c) const { return start_[c]; }

 private:
  static constexpr int block_bits = 12;
  std::vector<uint32_t> block_first_, start_, end_;
};

// The file's coordinates as the mesh's vertices take them (phase 3), read from where the
// parse left them: no array of them is made (a MB of fresh pages costs 0.4-2.5 ms of CPU
// on this project's machines, more the bigger the load: bench/RESULTS.md, "Issue 34 item
// 2: the load, quiet and at 10M"), a vertex computes its own.
class Coordinates {
 public:
  // Positions relative to Mesh::offset in float, as one pass over the `v` would make them.
  Vec3 position(uint32_t v) const {
    const size_t c = v_chunk_(v);
    const double* p = v_[c] + 3 * size_t(v - v_chunk_.start(c));
    return {float(p[0] - centre_[0]), float(p[1] - centre_[1]), float(p[2] - centre_[2])};
  }
  // A unit `vn`; zero for one of zero or non-finite length ("no normal": the averaged one
  // is used).
  Vec3 normal(uint32_t vn) const {
    const size_t c = vn_chunk_(vn);
    const float* p = vn_[c] + 3 * size_t(vn - vn_chunk_.start(c));
    return normalize_or(Vec3{p[0], p[1], p[2]}, Vec3{0, 0, 0});
  }
  TexCoord coord(uint32_t vt) const {
    const size_t c = vt_chunk_(vt);
    const float* p = uv_[c] + 2 * size_t(vt - vt_chunk_.start(c));
    return {p[0], p[1]};
  }
  size_t positions() const { return positions_; }
  // Whether vertices are split by `vt` and carry it: a material has a map and the file has `vt`.
  bool keep_coords() const { return keep_coords_; }

 private:
  friend void make_coordinates(const std::vector<Chunk>&, const std::vector<Ranges>&, bool, Mesh&, Coordinates&);
  double centre_[3] = {0, 0, 0};
  size_t positions_ = 0;
  bool keep_coords_ = false;
  std::vector<const double*> v_;  // per chunk, its first `v` (x y z)
  std::vector<const float*> vn_, uv_;
  ChunkOfIndex v_chunk_, vn_chunk_, vt_chunk_;
};

// The bounding-box centre as Mesh::offset, the counts, and the chunks' coordinates found
// (the parse's arrays must outlive `out`).
void make_coordinates(const std::vector<Chunk>& chunks, const std::vector<Ranges>& ranges, bool keep_coords, Mesh& mesh,
                      Coordinates& out);

}  // namespace shadecast::obj
