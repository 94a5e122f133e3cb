// SPDX-License-Identifier: Apache-2.0
// Phases 1-3 of the OBJ reader (obj_phases.h).
#include "scene/obj_phases.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <filesystem>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "shadecast/base/error.h"

namespace shadecast::obj {
namespace {

// Statements of the OBJ format the renderer does not use, and why.
struct Skipped {
  const char* kind;
  const char* why;
};
constexpr Skipped skipped_kinds[] = {
    {"vt", "texture coordinates: no material of this file has a texture map (map_Ka, map_Kd, map_Ks); checked, then "
           "unused"},
    {"l", "lines: only faces are rendered"},
    {"p", "points: only faces are rendered"},
    {"vp", "free-form geometry is not tessellated"}, {"cstype", "free-form geometry is not tessellated"},
    {"deg", "free-form geometry is not tessellated"}, {"bmat", "free-form geometry is not tessellated"},
    {"step", "free-form geometry is not tessellated"}, {"curv", "free-form geometry is not tessellated"},
    {"curv2", "free-form geometry is not tessellated"}, {"surf", "free-form geometry is not tessellated"},
    {"parm", "free-form geometry is not tessellated"}, {"trim", "free-form geometry is not tessellated"},
    {"hole", "free-form geometry is not tessellated"}, {"scrv", "free-form geometry is not tessellated"},
    {"sp", "free-form geometry is not tessellated"}, {"end", "free-form geometry is not tessellated"},
    {"con", "free-form geometry is not tessellated"},
    {"mg", "display and render attributes are not used"}, {"bevel", "display and render attributes are not used"},
    {"c_interp", "display and render attributes are not used"},
    {"d_interp", "display and render attributes are not used"}, {"lod", "display and render attributes are not used"},
    {"usemap", "texture maps are not used"}, {"maplib", "texture maps are not used"},
    {"shadow_obj", "display and render attributes are not used"},
    {"trace_obj", "display and render attributes are not used"},
    {"ctech", "free-form geometry is not tessellated"}, {"stech", "free-form geometry is not tessellated"},
    {"call", "file inclusion is not supported"}, {"csh", "shell commands are not run"},
    {"vw", "skin weights (a tinyobjloader extension) are not used"},
};

std::string why_skipped(const std::string& kind) {
  for (const Skipped& s : skipped_kinds)
    if (kind == s.kind) return s.why;
  return "not an OBJ statement the reader knows";
}

// The index of texture file `t` in mesh.textures (each path once), after checking that
// it can be opened: a missing or unreadable file is an error naming the MTL and line,
// or, with MissingTextures::warn, no map (the constant alone) and a note in `missing`.
uint32_t texture_index(Mesh& mesh, const TextureFile& t, const ObjOptions& options, std::vector<std::string>& missing) {
  for (size_t i = 0; i < mesh.textures.size(); ++i)
    if (mesh.textures[i].path == t.path) return uint32_t(i);
  std::error_code ec;
  const bool regular = std::filesystem::is_regular_file(t.path, ec);
  const bool readable = regular && ::access(t.path.c_str(), R_OK) == 0;
  if (!readable) {
    struct stat st {};
    const bool loop = ::stat(t.path.c_str(), &st) != 0 && errno == ELOOP;  // exists() says "not found" for a loop
    const std::string what = fmt::format("{}:{}: `{}`: texture file \"{}\" {}", t.mtl, t.line, t.statement, escaped(t.path),
                                         loop ? "is a loop of symbolic links"
                                         : !std::filesystem::exists(t.path, ec) ? "not found"
                                         : !regular                        ? "is not a regular file"
                                                                           : "cannot be read");
    if (options.missing_textures == MissingTextures::error)
      throw InputError(what + " (--missing-textures warn renders with the material's constant instead)");
    missing.push_back(what);
    const auto same = [&](const TextureFile& m) { return m.path == t.path; };
    if (std::none_of(mesh.missing_textures.begin(), mesh.missing_textures.end(), same)) mesh.missing_textures.push_back(t);
    return no_index;
  }
  mesh.textures.push_back(t);
  return uint32_t(mesh.textures.size() - 1);
}

// Calls f(chunk index, the file line of the chunk's first line) for each chunk in file order.
template <class F>
void for_each_chunk(const std::vector<Chunk>& chunks, F&& f) {
  size_t first_line = 1;
  for (size_t i = 0; i < chunks.size(); ++i) {
    f(i, first_line);
    first_line += chunks[i].lines;
  }
}

}  // namespace

// 1. The text cut at line ends into chunks of about `chunk_bytes` (the last line of a
// chunk is whole), parsed in parallel; the first failed chunk in file order names the error.
std::vector<Chunk> parse_chunks(std::string_view text, size_t chunk_bytes, tbb::task_arena& arena,
                                tbb::enumerable_thread_specific<ThreadStore>& stores, const ChunkDone& chunk_done,
                                const std::string& file) {
  std::vector<Chunk> chunks;
  const char* const end = text.data() + text.size();
  for (const char* b = text.data(); b < end;) {
    const char* e = b + std::min(chunk_bytes, size_t(end - b));
    while (e < end && e[-1] != '\n') ++e;
    Chunk c;
    c.begin = b;
    c.end = e;
    c.file_bytes = text.size();
    chunks.push_back(std::move(c));
    b = e;
  }
  arena.execute([&] {
    tbb::parallel_for(size_t(0), chunks.size(), [&](size_t i) {
      Chunk& c = chunks[i];
      try {
        parse_chunk(c, nullptr, &stores.local());
      } catch (LocalError& e) {
        c.failed = true;
        c.error = std::move(e);
      }
      if (chunk_done) chunk_done(c.begin, c.end);
    });
  });
  for_each_chunk(chunks, [&](size_t i, size_t first_line) {
    const Chunk& c = chunks[i];
    if (c.failed)
      throw InputError(fmt::format("{}:{}:{}: {}", file, first_line + c.error.line - 1, c.error.column, c.error.message));
  });
  return chunks;
}

// 2a. Every chunk's global `v`/`vn`/`vt` offsets (prefix counts) and the file's totals.
std::vector<Ranges> prefix_counts(const std::vector<Chunk>& chunks, const std::string& file) {
  std::vector<Ranges> ranges(chunks.size());
  uint64_t total[3] = {0, 0, 0};
  for (size_t i = 0; i < chunks.size(); ++i) {
    const uint64_t local[3] = {chunks[i].v.size() / 3, chunks[i].vn.size() / 3, chunks[i].vt};
    for (int k = 0; k < 3; ++k) {
      ranges[i].prefix[k] = total[k];
      total[k] += local[k];
    }
  }
  for (int k = 0; k < 3; ++k)
    if (total[k] > uint64_t(INT32_MAX))
      throw InputError(fmt::format("{}: more than {} {} lines", file, INT32_MAX, kind_lines[k]));
  for (Ranges& r : ranges) std::copy(total, total + 3, r.total);
  return ranges;
}

// 2b. Every index checked against the totals; the first chunk with a bad one is parsed
// again, sequentially, with its ranges, to name the line and column.
void check_index_ranges(const std::vector<Chunk>& chunks, const std::vector<Ranges>& ranges, const std::string& file) {
  for_each_chunk(chunks, [&](size_t i, size_t first_line) {
    const Chunk& c = chunks[i];
    bool bad = false;
    for (int k = 0; k < 3; ++k)
      bad = bad || c.max_index[k] > ranges[i].total[k] || int64_t(ranges[i].prefix[k]) + c.min_target[k] < 0;
    if (!bad) return;
    Chunk again;
    again.begin = c.begin;
    again.end = c.end;
    try {
      parse_chunk(again, &ranges[i], nullptr);
    } catch (LocalError& e) {
      throw InputError(fmt::format("{}:{}:{}: {}", file, first_line + e.line - 1, e.column, e.message));
    }
    throw InputError(fmt::format("{}: an index is out of range", file));  // not reached
  });
}

// 2c. Relative (negative) indices made global, in parallel; their lists freed.
void resolve_relative_indices(std::vector<Chunk>& chunks, const std::vector<Ranges>& ranges, tbb::task_arena& arena) {
  arena.execute([&] {
    tbb::parallel_for(size_t(0), chunks.size(), [&](size_t i) {
      Chunk& c = chunks[i];
      const auto resolve = [&](std::vector<Relative>& relative, Span<uint32_t>& corners, Kind kind) {
        for (const Relative& r : relative) corners[r.slot] = uint32_t(int64_t(ranges[i].prefix[kind]) + r.target);
        std::vector<Relative>().swap(relative);
      };
      resolve(c.relative_v, c.corner_v, kv);
      resolve(c.relative_vn, c.corner_vn, kvn);
      resolve(c.relative_vt, c.corner_vt, kvt);
    });
  });
}

// 2d. The materials of every MTL an `mtllib` names (each file once), in file order, their
// texture files checked (texture_index).
std::vector<NamedMaterial> load_material_libraries(const std::vector<Chunk>& chunks, const std::string& file,
                                                   const MtlLookup& mtl, const ObjOptions& options, Mesh& mesh) {
  std::vector<NamedMaterial> named;
  std::vector<std::string> missing;  // texture files not found, under MissingTextures::warn
  std::unordered_set<std::string> loaded;
  // Each name's first definition (MTL file, line): one in an earlier MTL file wins (the first
  // of a name is used, resolve_usemtl), so a later file's is said, once for all of them.
  std::unordered_map<std::string, std::pair<std::string, size_t>> defined_at;
  std::string first_redefined;
  size_t redefined = 0;
  for_each_chunk(chunks, [&](size_t i, size_t first_line) {
    for (const Mtllib& lib : chunks[i].mtllib) {
      const size_t line = first_line + lib.line - 1;
      if (lib.names.empty()) mesh.warnings.push_back(fmt::format("{}:{}: `mtllib` names no file", file, line));
      for (const std::string& name : lib.names) {
        if (!loaded.insert(name).second) continue;
        const std::optional<MtlText> m = mtl ? mtl(name) : std::nullopt;
        if (!m) {
          mesh.warnings.push_back(fmt::format(
              "{}:{}: material library \"{}\" not found; its materials get the default material", file, line, name));
          continue;
        }
        std::vector<NamedMaterial> more;
        std::vector<TextureFile> files;
        try {
          more = parse_mtl(m->text, m->file, mesh.warnings, files);
        } catch (const InputError& e) {
          // The OBJ first (the line that names the MTL), then the MTL's own file:line.
          throw InputError(fmt::format("{}:{}: in the material library it names: {}", file, line, e.what()));
        }
        for (NamedMaterial& nm : more) {
          const auto [first, fresh] = defined_at.try_emplace(nm.name, m->file, nm.line);
          if (!fresh && first->second.first != m->file && redefined++ == 0)  // within one file: parse_mtl says it
            first_redefined = fmt::format("{}:{}: material \"{}\" is defined again (first at {}:{}); the first "
                                          "definition is used", m->file, nm.line, unquoted(nm.name),
                                          first->second.first, first->second.second);
          for (TextureMap* map : {&nm.maps.ka, &nm.maps.kd, &nm.maps.ks})
            if (map->present()) map->texture = texture_index(mesh, files[map->texture], options, missing);
          named.push_back(std::move(nm));
        }
      }
    }
  });
  if (redefined > 0)
    mesh.warnings.push_back(first_redefined + (redefined == 1 ? std::string()
                                               : fmt::format(" ({} such materials in all)", redefined)));
  if (!missing.empty())
    mesh.warnings.push_back(fmt::format(
        "{}{}; {} rendered with the material's constant alone (--missing-textures warn)", missing[0],
        missing.size() > 1 ? fmt::format(" (and {} more texture files)", missing.size() - 1) : "",
        missing.size() > 1 ? "their maps are" : "its map is"));
  return named;
}

// 2e. Each `usemtl` event's material id, per chunk, in file order (so the warnings come
// in file order): the first material of a name (hashed: 100k `usemtl` of 100k materials
// searched the list each time, 45 s); an undefined name gets `default_id`, and all
// undefined names make one warning with their count.
std::vector<std::vector<uint32_t>> resolve_usemtl(const std::vector<Chunk>& chunks,
                                                  const std::vector<NamedMaterial>& named, uint32_t default_id,
                                                  const std::string& file, std::vector<std::string>& warnings) {
  std::unordered_map<std::string, uint32_t> material_of_name;
  for (size_t i = 0; i < named.size(); ++i) material_of_name.try_emplace(named[i].name, uint32_t(i));
  std::unordered_set<std::string> unknown;
  std::string first_unknown;
  size_t first_unknown_line = 0;
  std::vector<std::vector<uint32_t>> event_material(chunks.size());
  for_each_chunk(chunks, [&](size_t i, size_t first_line) {
    for (const Usemtl& u : chunks[i].usemtl) {
      const auto it = material_of_name.find(u.name);
      event_material[i].push_back(it != material_of_name.end() ? it->second : default_id);
      if (it == material_of_name.end() && unknown.insert(u.name).second && unknown.size() == 1)
        first_unknown = u.name, first_unknown_line = first_line + u.line - 1;
    }
  });
  if (unknown.size() == 1)
    warnings.push_back(fmt::format(
        "{}:{}: material \"{}\" is not defined by any MTL file; its faces get the default material", file,
        first_unknown_line, unquoted(first_unknown)));
  else if (unknown.size() > 1)
    warnings.push_back(fmt::format("{}:{}: {} material names are not defined by any MTL file (the first: \"{}\"); "
                                   "their faces get the default material",
                                   file, first_unknown_line, unknown.size(), unquoted(first_unknown)));
  return event_material;
}

namespace {

// The file line of chunk-local face `face` (the chunk's `f` lines counted from its first
// line): found again for a warning, since faces keep no line.
size_t face_line(const Chunk& c, size_t first_line, size_t face) {
  size_t line = first_line, faces = 0;
  for (const char* p = c.begin; p < c.end; p = next_line(line_end(p, c.end), c.end), ++line) {
    const char* q = p;
    if (keyword_at(q, c.end) == "f" && faces++ == face) return line;
  }
  return first_line;
}

}  // namespace

// 2g. Faces under a material with a map whose corners do not all name a `vt`: their
// corners have no texture coordinate, so the whole face is looked up at (0, 0), one
// texel of each map. Said once, at the first such face, with the count.
void warn_faces_without_coordinates(const std::vector<Chunk>& chunks,
                                    const std::vector<std::vector<uint32_t>>& event_material, uint32_t default_id,
                                    const std::vector<NamedMaterial>& named, const std::string& file,
                                    std::vector<std::string>& warnings) {
  uint32_t material = default_id;
  size_t count = 0, line = 0;
  uint32_t first_material = 0;
  for_each_chunk(chunks, [&](size_t i, size_t first_line) {
    const Chunk& c = chunks[i];
    size_t corner = 0, event = 0;
    for (size_t face = 0; face < c.face_size.size(); corner += c.face_size[face], ++face) {
      while (event < c.usemtl.size() && c.usemtl[event].face <= face) material = event_material[i][event++];
      if (material >= named.size() || !named[material].maps.any()) continue;
      bool all = corner + c.face_size[face] <= c.corner_vt.size();
      for (size_t k = corner; all && k < corner + c.face_size[face]; ++k) all = c.corner_vt[k] != none;
      if (all || count++ > 0) continue;
      line = face_line(c, first_line, face);
      first_material = material;
    }
  });
  if (count == 0) return;
  warnings.push_back(fmt::format(
      "{}:{}: a face of material \"{}\", which has a texture map, gives no `vt` for its corners{}; such a face is "
      "looked up at texture coordinate (0, 0), one texel of the map, all over (give each corner a `vt`: f v/vt ...)",
      file, line, unquoted(named[first_material].name),
      count == 1 ? std::string() : fmt::format(" ({} such faces in all)", count)));
}

// 2f. One warning per kind of skipped statement, in order of first appearance (the first
// 32 kinds named, the rest lumped), and one for ignored vertex colours. `vt` is not
// skipped where a material has a map.
void warn_skipped(std::vector<Chunk>& chunks, bool any_maps, const std::string& file,
                  std::vector<std::string>& warnings) {
  SkipCounts skips;
  uint64_t colours = 0;
  for (Chunk& c : chunks) {
    colours += c.colours;
    for (const SkipCount& s : c.skips.list)
      if (!(any_maps && s.kind == "vt")) skips.add(s.kind, s.count);
    c.skips = SkipCounts{};
  }
  constexpr size_t named_kinds = 32;
  size_t others = 0;
  for (size_t i = named_kinds; i < skips.list.size(); ++i) others += skips.list[i].count;
  for (size_t i = 0; i < std::min(named_kinds, skips.list.size()); ++i) {
    const SkipCount& s = skips.list[i];
    const char* const plural = s.count == 1 ? "" : "s";
    if (s.kind.empty())  // not shown: it may be any text (atomic: a file named by mistake)
      warnings.push_back(fmt::format("{}: skipped {} line{} that start with no OBJ keyword", file, s.count, plural));
    else
      warnings.push_back(
          fmt::format("{}: skipped {} `{}` statement{} ({})", file, s.count, s.kind, plural, why_skipped(s.kind)));
  }
  if (others > 0)
    warnings.push_back(fmt::format("{}: skipped {} more statement{} of {} other unknown kinds", file, others,
                                   others == 1 ? "" : "s", skips.list.size() - named_kinds));
  if (colours > 0)
    warnings.push_back(fmt::format(
        "{}: ignored the r g b vertex colours of {} `v` line{} (colours come from the material)", file, colours,
        colours == 1 ? "" : "s"));
}

ChunkOfIndex::ChunkOfIndex(const std::vector<Ranges>& ranges, Kind kind) {
  const size_t n = ranges.size();
  const uint64_t total = n ? ranges[0].total[kind] : 0;
  start_.resize(n);
  end_.resize(n);
  for (size_t c = 0; c < n; ++c) {
    start_[c] = uint32_t(ranges[c].prefix[kind]);
    end_[c] = uint32_t(c + 1 < n ? ranges[c + 1].prefix[kind] : total);
  }
  block_first_.resize(size_t(total >> block_bits) + 1);
  size_t c = 0;
  for (size_t b = 0; b < block_first_.size(); ++b) {
    while (c + 1 < n && end_[c] <= (uint64_t(b) << block_bits)) ++c;
    block_first_[b] = uint32_t(c);
  }
}

// 3. The bounding-box centre (min and max are exact, so the merge order cannot change
// them) as Mesh::offset; each chunk's coordinates found where the parse left them (the
// vertices compute their positions relative to the centre, unit normals and (u, v) from
// them, Coordinates).
void make_coordinates(const std::vector<Chunk>& chunks, const std::vector<Ranges>& ranges, bool keep_coords, Mesh& mesh,
                      Coordinates& out) {
  const uint64_t* const total = ranges.empty() ? nullptr : ranges[0].total;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  bool any = false;
  for (const Chunk& c : chunks) {
    if (c.v.empty()) continue;
    for (int k = 0; k < 3; ++k) {
      lo[k] = any ? std::min(lo[k], c.lo[k]) : c.lo[k];
      hi[k] = any ? std::max(hi[k], c.hi[k]) : c.hi[k];
    }
    any = true;
  }
  mesh.offset = {(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
  out.centre_[0] = mesh.offset.x;
  out.centre_[1] = mesh.offset.y;
  out.centre_[2] = mesh.offset.z;
  out.positions_ = total ? size_t(total[kv]) : 0;
  out.keep_coords_ = keep_coords && total && total[kvt] > 0;
  mesh.position_count = uint32_t(out.positions_);
  mesh.normal_count = uint32_t(total ? total[kvn] : 0);
  for (const Chunk& c : chunks) {
    out.v_.push_back(c.v.begin());
    out.vn_.push_back(c.vn.begin());
    out.uv_.push_back(c.uv.begin());
  }
  out.v_chunk_ = ChunkOfIndex(ranges, kv);
  out.vn_chunk_ = ChunkOfIndex(ranges, kvn);
  out.vt_chunk_ = ChunkOfIndex(ranges, kvt);
}

}  // namespace shadecast::obj
