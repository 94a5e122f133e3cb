// SPDX-License-Identifier: Apache-2.0
// The OBJ reader behind load_obj / parse_obj (mesh_loader.h, docs/obj.md): text in, Mesh
// out. The MTL files an OBJ names are asked for through `MtlLookup`, so the same reader
// serves files on disk and text in memory.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "scene/mesh.h"

namespace shadecast {

// Where a load's time went (bench/load.cpp), in seconds.
struct ObjTimes {
  double parse = 0;    // the chunks, parsed in parallel (numbers, indices, statements)
  double resolve = 0;  // prefix counts, index ranges, MTL files, the centre
  double build = 0;    // vertex dedup and triangulation, in file order
  size_t bytes = 0, chunks = 0;
};

struct ObjOptions {
  int threads = 0;           // TBB threads for the parse; 0: TBB's default
  size_t chunk_bytes = 0;    // bytes per parse task (rounded up to a line end); 0: automatic
  ObjTimes* times = nullptr;  // filled in where given
  MissingTextures missing_textures = MissingTextures::error;
};

struct MtlText {
  std::string file;  // for messages
  std::string text;
};
// Given the name an `mtllib` line gives, the MTL's text, or nullopt where there is none.
using MtlLookup = std::function<std::optional<MtlText>(const std::string& name)>;
// Called once per parsed chunk with its bytes, which the reader reads again only to
// name the line of an error; load_obj drops the mapped pages there.
using ChunkDone = std::function<void(const char* begin, const char* end)>;

Mesh read_obj(std::string_view text, const std::string& file, const MtlLookup& mtl, const ObjOptions& options,
              const ChunkDone& chunk_done = {});

}  // namespace shadecast
