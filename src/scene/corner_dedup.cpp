// SPDX-License-Identifier: Apache-2.0
// Phase 4 of the OBJ reader (corner_dedup.h), in parallel with one pass's numbering.
//
// A vertex's number is how many distinct vertices were first seen before it in file
// order, so the numbering follows from two facts per corner: which vertex it is, and
// whether it is that vertex's first corner. Two corners can be the same vertex only if
// they share an OBJ position, so the positions are cut into one range per thread and
// each range's corners, visited in file order, are deduplicated on their own
// (VertexChains): a corner gets its range-local vertex and a first-corner flag. Counting
// the flags per chunk and a prefix over the chunks number the first corners as one
// sequential pass would; the other corners take their vertex's number. Every step is
// per range or per chunk, and no step's result depends on how the work was split.
//
// Fresh pages are most of this phase's cost on this project's machines (bench/RESULTS.md,
// "Issue 34 item 2: the load, quiet and at 10M"), so besides the Mesh's own arrays it
// makes only a position's first vertex (4 bytes a position, zero in a fresh mapping, so
// never filled) and the chains (8 bytes a vertex, 16 where materials or maps can split
// one), whose links are then reused for the vertices' numbers; vertices read their
// coordinates from the parse.
#include "scene/corner_dedup.h"

#include <algorithm>
#include <atomic>
#include <deque>
#include <utility>

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "shadecast/base/error.h"
#include "scene/polygons.h"

namespace shadecast::obj {
namespace {

constexpr uint32_t first_corner = 0x80000000u;  // flag in a corner's entry; 2^31 corners at most

// Where a chunk's faces start in file order, and the material and smoothing group the
// events before it leave.
struct ChunkStart {
  size_t corner = 0, face = 0, triangle = 0;
  uint32_t material = 0, group = 0;
};

struct FaceTotals {
  size_t triangles = 0, faces = 0, corners = 0;
};

// The chunks' corner counts summed in parallel, then the prefix over the chunks.
std::vector<ChunkStart> chunk_starts(const std::vector<Chunk>& chunks,
                                     const std::vector<std::vector<uint32_t>>& event_material, uint32_t default_id,
                                     tbb::task_arena& arena, FaceTotals& totals) {
  std::vector<size_t> corners(chunks.size(), 0);
  arena.execute([&] {
    tbb::parallel_for(size_t(0), chunks.size(), [&](size_t i) {
      for (uint32_t n : chunks[i].face_size) corners[i] += n;
    });
  });
  std::vector<ChunkStart> starts(chunks.size());
  ChunkStart s{0, 0, 0, default_id, 0};
  for (size_t i = 0; i < chunks.size(); ++i) {
    const Chunk& c = chunks[i];
    starts[i] = s;
    s.corner += corners[i];
    s.triangle += corners[i] - 2 * c.face_size.size();  // n - 2 a face
    s.face += c.face_size.size();
    // The events after the chunk's last face still set the material of the next chunk.
    if (!c.usemtl.empty()) s.material = event_material[i].back();
    if (!c.smoothing.empty()) s.group = c.smoothing.back().group;
  }
  totals = {s.triangle, s.face, s.corner};
  return starts;
}

// The faces of chunk i in order: f(face, material, group, first corner, corners), the
// corner chunk-local.
template <class F>
void for_each_face(const Chunk& c, const std::vector<uint32_t>& event_material, const ChunkStart& start, F&& f) {
  uint32_t material = start.material, group = start.group;
  size_t corner = 0, event = 0, s_event = 0;
  for (size_t face = 0; face < c.face_size.size(); ++face) {
    while (event < c.usemtl.size() && c.usemtl[event].face <= face) material = event_material[event++];
    while (s_event < c.smoothing.size() && c.smoothing[s_event].face <= face) group = c.smoothing[s_event++].group;
    f(face, material, group, corner, c.face_size[face]);
    corner += c.face_size[face];
  }
}

// The dedup's shared state: the positions' ranges, their chains and the corners' entries.
class Dedup {
 public:
  Dedup(const std::vector<Chunk>& chunks, const std::vector<std::vector<uint32_t>>& event_material,
        const std::vector<ChunkStart>& starts, const Coordinates& coordinates, size_t corners, size_t ranges,
        bool big, uint32_t* entries, const Mesh& mesh)
      : chunks_(chunks), event_material_(event_material), starts_(starts), coordinates_(coordinates),
        keep_coords_(coordinates.keep_coords()), mesh_(mesh) {
    const size_t positions = coordinates.positions();
    ranges = std::max<size_t>(1, std::min(ranges, positions));
    scale_ = (uint64_t(ranges) << 32) / std::max<size_t>(1, positions);
    // A material or `vt` can split a vertex only where some chunk names a material or a map is in use.
    const bool keyed = keep_coords_ || std::any_of(chunks.begin(), chunks.end(), [](const Chunk& c) {
                         return !c.usemtl.empty();
                       });
    for (size_t r = 0; r < ranges; ++r) chains_.emplace_back(big, keyed);
    fresh_.assign(ranges, std::vector<uint32_t>(chunks.size(), 0));
    first_of_.use_huge_pages(big);
    own_entries_.use_huge_pages(big);
    first_of_.resize_for_overwrite(positions);  // zero (no vertex yet): its range's thread touches it first
    if (!entries) own_entries_.resize_for_overwrite(corners);
    entry_ = entries ? entries : own_entries_.data();
  }
  size_t ranges() const { return chains_.size(); }

  // The texture coordinate a corner's vertex is split by: none where its material has no map.
  uint32_t corner_vt(const Chunk& c, uint32_t material, size_t corner) const {
    if (!keep_coords_) return none;
    const bool textured = material < mesh_.material_maps.size() && mesh_.material_maps[material].any();
    return textured && corner < c.corner_vt.size() ? c.corner_vt[corner] : none;
  }

  // Chunk i's corners in order: f(corner, its face's material); without a face walk where
  // the chunk has no `usemtl` (one material throughout).
  template <class F>
  void for_each_corner(size_t i, F&& f) const {
    const Chunk& c = chunks_[i];
    if (c.usemtl.empty()) {
      for (size_t k = 0; k < c.corner_v.size(); ++k) f(k, starts_[i].material);
      return;
    }
    for_each_face(c, event_material_[i], starts_[i], [&](size_t, uint32_t material, uint32_t, size_t first, uint32_t n) {
      for (size_t k = first; k < first + n; ++k) f(k, material);
    });
  }

  // Range r's corners in file order, each given its range-local vertex and first flag.
  // (The loops read through local pointers: most corners are another range's, skipped,
  // and the arrays' own members would be loaded again for each.)
  void dedup_range(size_t r) {
    VertexChains& chains = chains_[r];
    uint32_t* const first_of = first_of_.data();
    const uint64_t scale = scale_;
    for (size_t i = 0; i < chunks_.size(); ++i) {
      const Chunk& c = chunks_[i];
      const uint32_t* const corner_v = c.corner_v.begin();
      const uint32_t* const corner_vn = c.corner_vn.begin();
      uint32_t* const entry = entry_ + starts_[i].corner;
      uint32_t made = 0;
      for_each_corner(i, [&](size_t k, uint32_t material) {
        const uint32_t v = corner_v[k];
        if (range_of(v, scale) != r) return;
        bool fresh;
        const uint32_t id = chains.find(first_of, v, corner_vn[k], material, corner_vt(c, material, k), fresh);
        entry[k] = id | (fresh ? first_corner : 0);
        made += fresh;
      });
      fresh_[r][i] = made;
    }
  }

  // Chunk i's first corners numbered from `first` on, in order, their vertices made.
  void number_chunk(size_t i, uint32_t first, Mesh& mesh) {
    const Chunk& c = chunks_[i];
    const uint32_t* const corner_v = c.corner_v.begin();
    const uint32_t* const corner_vn = c.corner_vn.begin();
    uint32_t* const entry = entry_ + starts_[i].corner;
    uint32_t* const* const numbers = numbers_.data();
    const uint64_t scale = scale_;
    Vec3* const positions = mesh.positions.data();
    Vec3* const normals = mesh.normals.data();
    uint32_t* const position_id = mesh.position_id.data();
    for_each_corner(i, [&](size_t k, uint32_t material) {
      const uint32_t e = entry[k];
      if (!(e & first_corner)) return;
      const uint32_t v = corner_v[k], vn = corner_vn[k], id = first++;
      numbers[range_of(v, scale)][e & ~first_corner] = id;
      entry[k] = id | first_corner;
      positions[id] = coordinates_.position(v);
      normals[id] = vn != none ? coordinates_.normal(vn) : Vec3{0, 0, 0};
      position_id[id] = v;
      if (keep_coords_) {
        const uint32_t vt = corner_vt(c, material, k);
        mesh.uvs[id] = vt != none ? coordinates_.coord(vt) : TexCoord{};
      }
    });
  }

  // Chunk i's corners as vertex numbers (after every chunk's number_chunk).
  void resolve_chunk(size_t i) {
    const Chunk& c = chunks_[i];
    const uint32_t* const corner_v = c.corner_v.begin();
    uint32_t* const entry = entry_ + starts_[i].corner;
    uint32_t* const* const numbers = numbers_.data();
    const uint64_t scale = scale_;
    for (size_t k = 0, n = c.corner_v.size(); k < n; ++k) {
      const uint32_t e = entry[k];
      entry[k] = e & first_corner ? e & ~first_corner : numbers[range_of(corner_v[k], scale)][e];
    }
  }
  // Once every range's corners are found: where each range's vertices get their numbers.
  void start_numbering() {
    for (VertexChains& chains : chains_) numbers_.push_back(chains.numbers());
  }
  // Chunk i's first corners, over every range.
  size_t first_corners(size_t i) const {
    size_t n = 0;
    for (const std::vector<uint32_t>& f : fresh_) n += f[i];
    return n;
  }
  const uint32_t* vertices(size_t i) const { return entry_ + starts_[i].corner; }

 private:
  const std::vector<Chunk>& chunks_;
  const std::vector<std::vector<uint32_t>>& event_material_;
  const std::vector<ChunkStart>& starts_;
  const Coordinates& coordinates_;
  const bool keep_coords_;
  const Mesh& mesh_;
  // The range of position v: monotonic, below the range count (a multiply, not a division).
  static size_t range_of(uint32_t v, uint64_t scale) { return size_t((uint64_t(v) * scale) >> 32); }
  uint64_t scale_ = 0;
  // Per range: its chains, then (numbers()) range-local vertex -> number.
  std::deque<VertexChains> chains_;
  std::vector<uint32_t*> numbers_;
  std::vector<std::vector<uint32_t>> fresh_;  // per range and chunk: the first corners
  // Per corner in file order: its vertex, range-local with the first flag until numbered.
  // Where every face is a triangle, the Mesh's own triangles (corners in the same order).
  uint32_t* entry_ = nullptr;
  ThpBuffer<uint32_t> first_of_, own_entries_;
};

// One face's triangles appended to the mesh, and its polygon (a mesh with a face of more
// than three corners keeps every face as a polygon, mesh.h, MeshPolygons).
void add_face(const std::vector<uint32_t>& corners, uint32_t material, Mesh& mesh) {
  const size_t before = mesh.triangles.size();
  if (corners.size() == 3)  // the common case, as triangulate() does it
    mesh.triangles.push_back({{corners[0], corners[1], corners[2]}});
  else
    triangulate(corners, mesh.positions, mesh.triangles);
  // triangulate() cuts an n-gon into n - 2 triangles (fewer for a huge face that repeats its corners).
  const size_t made = mesh.triangles.size() - before;
  mesh.material_ids.insert(mesh.material_ids.end(), made, material);
  MeshPolygons& polygons = mesh.polygons;
  polygons.face_of.insert(polygons.face_of.end(), made, uint32_t(polygons.corner_start.size()));
  polygons.corner_start.push_back(uint32_t(polygons.corners.size()));
  polygons.corners.insert(polygons.corners.end(), corners.begin(), corners.end());
}

// Arrays resized at once (v.first to v.second elements): each reserved here, in the
// caller's malloc arena, then faulted in a 2 MiB slice a task (thp_buffer.h,
// resize_faulted_in), their value-initialisations side by side on the arena's threads:
// each is a serial pass that runs at about 2 GB/s here (16 MB of a million triangles' Mesh
// took 8 ms one after the other).
template <class... Vectors>
void sized_together(tbb::task_arena& arena, std::pair<Vectors*, size_t>... v) {
  (v.first->reserve(v.second), ...);
  arena.execute([&] { tbb::parallel_invoke([&] { resize_faulted_in(*v.first, v.second); }...); });
}

// The vertices made: numbered per chunk from the prefix of the first corners before it.
void make_vertices(Dedup& dedup, size_t chunk_count, bool keep_coords, tbb::task_arena& arena, Mesh& mesh) {
  std::vector<size_t> first(chunk_count + 1, 0);
  arena.execute([&] {
    tbb::parallel_for(size_t(0), dedup.ranges(), [&](size_t r) { dedup.dedup_range(r); });
  });
  dedup.start_numbering();
  for (size_t i = 0; i < chunk_count; ++i) first[i + 1] = first[i] + dedup.first_corners(i);
  const size_t vertices = first[chunk_count];
  sized_together(arena, std::pair(&mesh.positions, vertices), std::pair(&mesh.normals, vertices),
                 std::pair(&mesh.position_id, vertices), std::pair(&mesh.uvs, keep_coords ? vertices : 0));
  arena.execute([&] {
    tbb::parallel_for(size_t(0), chunk_count, [&](size_t i) { dedup.number_chunk(i, uint32_t(first[i]), mesh); });
    tbb::parallel_for(size_t(0), chunk_count, [&](size_t i) { dedup.resolve_chunk(i); });
  });
}

// Triangles alone: the dedup wrote the triangles in place; each face's material and group
// are written in parallel (the arrays sized with the triangles, build_faces).
bool triangles_in_parallel(const std::vector<Chunk>& chunks, const std::vector<std::vector<uint32_t>>& event_material,
                           const std::vector<ChunkStart>& starts, uint32_t default_id,
                           bool smoothing, tbb::task_arena& arena, Mesh& mesh) {
  std::atomic<bool> uses_default{false};
  arena.execute([&] {
    tbb::parallel_for(size_t(0), chunks.size(), [&](size_t i) {
      bool by_default = false;
      for_each_face(chunks[i], event_material[i], starts[i],
                    [&](size_t f, uint32_t material, uint32_t group, size_t, uint32_t) {
                      const size_t t = starts[i].face + f;
                      mesh.material_ids[t] = material;
                      if (smoothing) mesh.face_groups[t] = group;
                      by_default = by_default || material == default_id;
                    });
      if (by_default) uses_default = true;
    });
  });
  return uses_default;
}

// Some face is a polygon: the faces cut in file order, every face kept as a polygon.
bool polygons_in_order(const std::vector<Chunk>& chunks, const std::vector<std::vector<uint32_t>>& event_material,
                       const std::vector<ChunkStart>& starts, const Dedup& dedup, uint32_t default_id,
                       bool smoothing, const FaceTotals& totals, Mesh& mesh) {
  mesh.polygons.face_of.reserve(totals.triangles);
  mesh.polygons.corner_start.reserve(totals.faces + 1);
  mesh.polygons.corners.reserve(totals.corners);
  mesh.triangles.reserve(totals.triangles);
  mesh.material_ids.reserve(totals.triangles);
  if (smoothing) mesh.face_groups.reserve(totals.faces);
  bool by_default = false;
  std::vector<uint32_t> corners;
  for (size_t i = 0; i < chunks.size(); ++i) {
    const uint32_t* vertex = dedup.vertices(i);
    for_each_face(chunks[i], event_material[i], starts[i],
                  [&](size_t, uint32_t material, uint32_t group, size_t k, uint32_t n) {
                    if (smoothing) mesh.face_groups.push_back(group);
                    by_default = by_default || material == default_id;
                    corners.assign(vertex + k, vertex + k + n);
                    add_face(corners, material, mesh);
                  });
  }
  mesh.polygons.corner_start.push_back(uint32_t(mesh.polygons.corners.size()));
  return by_default;
}

}  // namespace

bool build_faces(const std::vector<Chunk>& chunks, const std::vector<std::vector<uint32_t>>& event_material,
                 uint32_t default_id, const Coordinates& coordinates, bool big, tbb::task_arena& arena, Mesh& mesh) {
  FaceTotals totals;
  const std::vector<ChunkStart> starts = chunk_starts(chunks, event_material, default_id, arena, totals);
  if (totals.corners >= first_corner)
    throw InputError(fmt::format("{}: more than {} face corners", mesh.source, first_corner - 1));
  const bool triangles_only = totals.triangles == totals.faces;
  // Smoothing groups, per OBJ face, where some `s` line exists; faces before the first
  // are off (0), as the OBJ format's default.
  const bool smoothing = std::any_of(chunks.begin(), chunks.end(), [](const Chunk& c) { return !c.smoothing.empty(); });
  static_assert(sizeof(Triangle) == 3 * sizeof(uint32_t));
  const size_t t = totals.triangles;
  if (triangles_only)
    sized_together(arena, std::pair(&mesh.triangles, t), std::pair(&mesh.material_ids, t),
                   std::pair(&mesh.face_groups, smoothing ? t : 0));
  Dedup dedup(chunks, event_material, starts, coordinates, totals.corners,
              size_t(std::max(1, arena.max_concurrency())), big,
              // No member access through data() of an empty array (UBSan: a file with no faces).
              triangles_only && !mesh.triangles.empty() ? mesh.triangles.data()->v : nullptr, mesh);
  make_vertices(dedup, chunks.size(), coordinates.keep_coords(), arena, mesh);
  if (triangles_only) return triangles_in_parallel(chunks, event_material, starts, default_id, smoothing, arena, mesh);
  return polygons_in_order(chunks, event_material, starts, dedup, default_id, smoothing, totals, mesh);
}

}  // namespace shadecast::obj
