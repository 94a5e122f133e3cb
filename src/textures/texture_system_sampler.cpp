// SPDX-License-Identifier: Apache-2.0
// The TextureSampler over OpenImageIO's TextureSystem (texture_system_sampler.h): the
// texels read_map gives (linear float RGB) served to the texture system from memory
// through a small ImageInput; it builds its MIP levels and tiles from them (automip).
#include "textures/texture_system_sampler.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>

#include <OpenImageIO/imageio.h>
#include <OpenImageIO/imagecache.h>
#include <OpenImageIO/texture.h>
#include <fmt/format.h>

#include "base/muted_stderr.h"
#include "scene/text_scan.h"
#include "textures/texel_reader.h"

namespace shadecast {
namespace {

using OIIO::TextureOpt;
using OIIO::TextureSystem;

// The linearised images, by the name the texture cache knows each by (ImageInput's
// creator takes no argument, so the input finds its image by name).
std::mutex registry_mutex;
std::map<std::string, std::shared_ptr<const LinearTexels>>& registry() {
  static std::map<std::string, std::shared_ptr<const LinearTexels>> images;
  return images;
}

class LinearInput final : public OIIO::ImageInput {
 public:
  const char* format_name() const override { return "shadecast-linear"; }
  bool open(const std::string& name, OIIO::ImageSpec& newspec) override {
    {
      std::lock_guard<std::mutex> lock(registry_mutex);
      const auto it = registry().find(name);
      if (it == registry().end()) return false;
      image_ = it->second;
    }
    m_spec = OIIO::ImageSpec(image_->width, image_->height, 3, OIIO::TypeDesc::FLOAT);
    newspec = m_spec;
    return true;
  }
  bool close() override { return true; }
  bool read_native_scanline(int subimage, int miplevel, int y, int /*z*/, void* data) override {
    if (subimage != 0 || miplevel != 0 || y < 0 || y >= image_->height) return false;
    const size_t row = size_t(image_->width) * 3;
    std::memcpy(data, image_->rgb.data() + size_t(y) * row, row * sizeof(float));
    return true;
  }

 private:
  std::shared_ptr<const LinearTexels> image_;
};
OIIO::ImageInput* create_linear_input() { return new LinearInput; }

// One texture system for the process, never destroyed: OpenImageIO 2.4 trips its own
// tile accounting (decr_tiles: m_mem_used >= 0) when one of several private texture
// systems is torn down while others are in use, so every sampler adds its files
// (under names of its own) to this one.
TextureSystem* texture_system() {
  static TextureSystem* const ts = [] {
    TextureSystem* t = TextureSystem::create(false);
    t->attribute("automip", 1);
    t->attribute("autotile", 64);
    t->attribute("max_memory_MB", 1024.0f);
    return t;
  }();
  return ts;
}

// The calling thread's state in the texture system (its tile microcache, its
// statistics), asked for once per thread: a lookup given none finds it in thread-specific
// storage each time (boost's thread_specific_ptr in OpenImageIO 2.4: 2.5% of a textured
// frame's CPU time in perf, 0 to 9% of a lookup's in bench/texture_lookups). Valid for
// the thread's life, as the one texture system is.
TextureSystem::Perthread* perthread() {
  thread_local TextureSystem::Perthread* const info = texture_system()->get_perthread_info();
  return info;
}

// The texture system's MIP mode for each filter (render_settings.h). OneLevel reads the
// coarser of the two levels trilinear would blend (OpenImageIO 2.4's compute_miplevels),
// so it blurs a little rather than aliases.
TextureOpt::MipMode mip_mode(TextureFilter filter) {
  switch (filter) {
    case TextureFilter::trilinear: return TextureOpt::MipModeTrilinear;
    case TextureFilter::bilinear: return TextureOpt::MipModeOneLevel;
    case TextureFilter::no_mip: return TextureOpt::MipModeNoMIP;
  }
  return TextureOpt::MipModeTrilinear;
}

class OiioSampler final : public TextureSampler {
 public:
  explicit OiioSampler(const std::vector<TextureFile>& files, std::vector<std::string>& failures)
      : ts_(texture_system()) {
    static std::atomic<uint64_t> instances{0};
    const uint64_t me = ++instances;
    for (size_t i = 0; i < files.size(); ++i) {
      ReadMap read = read_map(files[i].path);
      if (read.texels.width == 0) {
        failures.push_back(fmt::format("{}:{}: `{}`: texture file \"{}\" cannot be decoded: {}", files[i].mtl,
                                       files[i].line, files[i].statement, text::escaped(files[i].path), read.error));
        handles_.push_back(nullptr);
        images_.push_back(nullptr);
        continue;
      }
      const TexelLevel& t = read.texels;
      auto image = std::make_shared<const LinearTexels>(
          LinearTexels{t.width, t.height, std::vector<float>(t.rgb.data(), t.rgb.data() + t.rgb.size())});
      const std::string name = fmt::format("shadecast-linear:{}:{}:{}", me, i, files[i].path);
      {
        std::lock_guard<std::mutex> lock(registry_mutex);
        registry()[name] = image;
      }
      names_.push_back(name);
      ts_->imagecache()->add_file(OIIO::ustring(name), &create_linear_input);
      TextureSystem::TextureHandle* h = ts_->get_texture_handle(OIIO::ustring(name));
      if (!h || !ts_->good(h)) {
        failures.push_back(fmt::format("{}:{}: `{}`: texture file \"{}\": {}", files[i].mtl, files[i].line,
                                       files[i].statement, text::escaped(files[i].path),
                                       one_line(ts_->geterror(), "no texture handle")));
        h = nullptr;
      }
      handles_.push_back(h);
      images_.push_back(h ? image : nullptr);
    }
  }
  // The files stay known to the process's texture system (its cache evicts their tiles
  // as any other's); the linearised base levels are shared with it and stay too.
  ~OiioSampler() override = default;

  Rgb sample(uint32_t texture, float s, float t, bool clamp, const TextureFootprint& f,
             TextureFilter filter) const override {
    TextureSystem::TextureHandle* h = texture < handles_.size() ? handles_[texture] : nullptr;
    if (!h) return Rgb{1, 1, 1};
    TextureOpt opt;
    opt.swrap = opt.twrap = clamp ? TextureOpt::WrapClamp : TextureOpt::WrapPeriodic;
    // Bilinear within a level for every filter (the texture system's default adds
    // anisotropic probes and bicubic magnification, 2.5x the cost of the frame's lookups
    // for a difference the box filter hides).
    opt.interpmode = TextureOpt::InterpBilinear;
    opt.mipmode = mip_mode(filter);
    float rgb[3] = {1, 1, 1};
    const bool footprint = filter != TextureFilter::no_mip;
    ts_->texture(h, perthread(), opt, s, t, footprint ? f.dsdx : 0, footprint ? f.dtdx : 0, footprint ? f.dsdy : 0,
                 footprint ? f.dtdy : 0, 3, rgb);
    return {rgb[0], rgb[1], rgb[2]};
  }

  LinearTexels base_level(uint32_t texture) const override {
    return texture < images_.size() && images_[texture] ? *images_[texture] : LinearTexels{};
  }

  float max_texel(uint32_t texture) const override {
    float most = 0;
    if (texture < images_.size() && images_[texture])
      for (const float v : images_[texture]->rgb) most = std::max(most, v);
    return most;
  }

  size_t memory_bytes() const override {
    size_t bytes = 0;
    for (const auto& i : images_)
      if (i) bytes += i->rgb.size() * sizeof(float);
    long long cache = 0;
    ts_->imagecache()->getattribute("stat:cache_memory_used", OIIO::TypeDesc::INT64, &cache);
    return bytes + size_t(cache);
  }

 private:
  TextureSystem* ts_;
  std::vector<TextureSystem::TextureHandle*> handles_;
  std::vector<std::shared_ptr<const LinearTexels>> images_;
  std::vector<std::string> names_;
};

}  // namespace

OpenedTextures open_texture_system_textures(const std::vector<TextureFile>& files) {
  OpenedTextures out;
  out.sampler = std::make_unique<OiioSampler>(files, out.failures);
  return out;
}

}  // namespace shadecast
