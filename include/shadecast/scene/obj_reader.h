// The OBJ reader behind load_obj / parse_obj (mesh_loader.h, docs/obj.md): text in, Mesh
// out. The MTL files an OBJ names are asked for through `MtlLookup`, so the same reader
// serves files on disk and text in memory.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "shadecast/scene/mesh.h"
#include "shadecast/scene/mesh_loader.h"

namespace shadecast {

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
