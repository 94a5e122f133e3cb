// SPDX-License-Identifier: Apache-2.0
// The strict, parallel OBJ reader (docs/obj.md).
//
// 1. The text is cut at line ends into chunks; TBB tasks parse them independently into
//    per-chunk arrays: `v` in double, `vn` in float, face corners as 0-based indices
//    (a relative index is kept aside with its chunk-local target), `usemtl`/`mtllib`
//    events, skipped-statement counts, and the greatest index / smallest relative target
//    of each kind. A syntax error stops its chunk; the first failed chunk in file order
//    gives the message, so which error is reported does not depend on the chunking.
// 2. Prefix counts over the chunks give every chunk its global `v`/`vn`/`vt` offsets;
//    index ranges are checked against them (the chunk of the first bad index is parsed
//    again, sequentially, to name its line), relative indices are resolved, the MTL files
//    loaded, `usemtl` names resolved, and the faces of a mapped material without `vt`
//    counted for a warning.
// 3. The bounding-box centre (an order-independent min/max); no coordinate array is made:
//    a vertex takes its position relative to the centre in float, its unit `vn` and its
//    `vt` from the parse's arrays (Coordinates), which are freed after the build.
// 4. The faces' (v, vn, material) corners are deduplicated into vertices, numbered as one
//    pass in file order would (first-seen numbering, as tinyobjloader, the tests' oracle,
//    numbers them): per range of positions in parallel, then numbered per chunk from a
//    prefix count; triangles are written in parallel, polygons cut in file order.
//
// The phases live in obj_phases.cpp (1-3, with a chunk's statements in
// obj_chunk_parser.cpp) and corner_dedup.cpp (4); the parse's arrays in thp_buffer.h.
#include "scene/obj_reader.h"

#include <algorithm>
#include <chrono>
#include <vector>

#include <fmt/format.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_arena.h>

#include "base/arena_threads.h"
#include "shadecast/base/error.h"
#include "scene/corner_dedup.h"
#include "scene/obj_phases.h"

namespace shadecast {
namespace {

using namespace obj;

// The text past a UTF-8 byte-order mark; UTF-16 is refused (it is not ASCII-compatible).
std::string_view without_byte_order_mark(std::string_view text, const std::string& file) {
  const auto byte = [&](size_t i) { return static_cast<unsigned char>(text[i]); };
  if (text.size() >= 2 && ((byte(0) == 0xFE && byte(1) == 0xFF) || (byte(0) == 0xFF && byte(1) == 0xFE)))
    throw InputError(fmt::format("{}: the file is UTF-16 encoded; OBJ files must be ASCII or UTF-8", file));
  if (text.size() >= 3 && byte(0) == 0xEF && byte(1) == 0xBB && byte(2) == 0xBF) text.remove_prefix(3);
  return text;
}

// The materials as the mesh holds them (texture maps only where some material has one),
// and the id of the default material that faces without a defined one get.
uint32_t add_materials(const std::vector<NamedMaterial>& named, Mesh& mesh) {
  const bool any_maps = std::any_of(named.begin(), named.end(), [](const NamedMaterial& nm) { return nm.maps.any(); });
  for (const NamedMaterial& nm : named) {
    mesh.materials.push_back(nm.material);
    if (any_maps) mesh.material_maps.push_back(nm.maps);
  }
  return uint32_t(mesh.materials.size());
}

// The bytes each parse task takes: the asked size (at most 1 GiB), or enough chunks for
// eight per thread, between 64 KiB and 4 MiB.
size_t chunk_size(size_t text_bytes, size_t concurrency, size_t asked) {
  if (asked > 0) return std::min(asked, size_t(1) << 30);
  return std::clamp<size_t>(text_bytes / (8 * concurrency), size_t(1) << 16, size_t(1) << 22);
}

}  // namespace

Mesh read_obj(std::string_view text, const std::string& file, const MtlLookup& mtl, const ObjOptions& options,
              const ChunkDone& chunk_done) {
  using clock = std::chrono::steady_clock;
  const auto since = [](clock::time_point t) { return std::chrono::duration<double>(clock::now() - t).count(); };
  auto t0 = clock::now();
  text = without_byte_order_mark(text, file);
  tbb::task_arena arena(arena_threads(options.threads));
  const size_t concurrency = size_t(std::max(1, arena.max_concurrency()));
  tbb::enumerable_thread_specific<ThreadStore> stores;
  std::vector<Chunk> chunks = parse_chunks(text, chunk_size(text.size(), concurrency, options.chunk_bytes), arena,
                                           stores, chunk_done, file);
  if (options.times) *options.times = {since(t0), 0, 0, text.size(), chunks.size()};
  t0 = clock::now();

  const std::vector<Ranges> ranges = prefix_counts(chunks, file);
  check_index_ranges(chunks, ranges, file);
  resolve_relative_indices(chunks, ranges, arena);
  Mesh mesh;
  mesh.source = file;
  const std::vector<NamedMaterial> named = load_material_libraries(chunks, file, mtl, options, mesh);
  const uint32_t default_id = add_materials(named, mesh);
  const auto event_material = resolve_usemtl(chunks, named, default_id, file, mesh.warnings);
  const bool any_maps = !mesh.material_maps.empty();
  warn_skipped(chunks, any_maps, file, mesh.warnings);
  if (any_maps) warn_faces_without_coordinates(chunks, event_material, default_id, named, file, mesh.warnings);

  const bool big = text.size() >= (size_t(8) << 20);
  Coordinates coordinates;  // reads the parse's arrays: they live until the build is done
  make_coordinates(chunks, ranges, any_maps, mesh, coordinates);
  if (options.times) options.times->resolve = since(t0);
  t0 = clock::now();

  const bool uses_default = build_faces(chunks, event_material, default_id, coordinates, big, arena, mesh);
  stores.clear();
  if (mesh.triangles.empty())
    throw InputError(fmt::format("{}: the mesh has no triangles (no `f` lines with 3 or more vertices)", file));
  if (uses_default) mesh.materials.push_back(Material{});
  if (uses_default && !mesh.material_maps.empty()) mesh.material_maps.push_back(MaterialMaps{});
  if (options.times) options.times->build = since(t0);
  return mesh;
}

}  // namespace shadecast
