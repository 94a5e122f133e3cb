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

// The file's coordinates, made once the chunks are parsed (phase 3).
struct Coordinates {
  ThpBuffer<Vec3> position, normal;  // positions relative to Mesh::offset; unit `vn` (zero: none)
  ThpBuffer<TexCoord> coord;         // only where a material has a map
};

void make_coordinates(const std::vector<Chunk>& chunks, const std::vector<Ranges>& ranges, bool keep_coords,
                      bool big, tbb::task_arena& arena, Mesh& mesh, Coordinates& out);

}  // namespace shadecast::obj
