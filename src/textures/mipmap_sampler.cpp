// SPDX-License-Identifier: Apache-2.0
// The TextureSampler the plugin opens (texture_plugin.h's open_oiio_textures): each file
// read once by OpenImageIO (texel_reader.h) into linear float texels, its pyramid built
// once (mipmap.h); lookups read the pyramid alone, so they share nothing that any
// thread writes.
#include <memory>

#include <fmt/format.h>

#include "scene/text_scan.h"
#include "scene/texture_plugin.h"
#include "textures/mipmap.h"
#include "textures/texel_reader.h"

namespace shadecast {
namespace {

class MipMapSampler final : public TextureSampler {
 public:
  explicit MipMapSampler(std::vector<std::unique_ptr<const MipMap>> maps) : maps_(std::move(maps)) {}

  Rgb sample(uint32_t texture, float s, float t, bool clamp, const TextureFootprint& f,
             TextureFilter filter) const override {
    const MipMap* m = at(texture);
    return m ? m->lookup(s, t, clamp, f, filter) : Rgb{1, 1, 1};
  }
  LinearTexels base_level(uint32_t texture) const override {
    const MipMap* m = at(texture);
    return m ? m->base_level() : LinearTexels{};
  }
  float max_texel(uint32_t texture) const override {
    const MipMap* m = at(texture);
    return m ? m->max_texel() : 1.0f;
  }
  size_t memory_bytes() const override {
    size_t bytes = 0;
    for (const auto& m : maps_)
      if (m) bytes += m->memory_bytes();
    return bytes;
  }

 private:
  const MipMap* at(uint32_t texture) const { return texture < maps_.size() ? maps_[texture].get() : nullptr; }
  std::vector<std::unique_ptr<const MipMap>> maps_;
};

}  // namespace

OpenedTextures open_oiio_textures(const std::vector<TextureFile>& files) {
  OpenedTextures out;
  std::vector<std::unique_ptr<const MipMap>> maps;
  for (const TextureFile& file : files) {
    const std::string where = fmt::format("{}:{}: `{}`: texture file \"{}\"", file.mtl, file.line, file.statement,
                                          text::escaped(file.path));  // the MTL's token, escaped as every one is
    ReadMap read = read_map(file.path);
    if (!read.warning.empty()) out.warnings.push_back(where + ": " + read.warning);
    if (read.texels.width == 0) {
      out.failures.push_back(where + " cannot be decoded: " + read.error);
      maps.push_back(nullptr);
      continue;
    }
    maps.push_back(std::make_unique<const MipMap>(std::move(read.texels)));
  }
  out.sampler = std::make_unique<MipMapSampler>(std::move(maps));
  return out;
}

}  // namespace shadecast
