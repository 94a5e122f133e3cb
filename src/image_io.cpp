#include "shadecast/image_io.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>
#include <unistd.h>

namespace shadecast {
namespace {

enum class Kind { exr, preview, unknown };

Kind kind_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".exr") return Kind::exr;
  if (ext == ".png" || ext == ".jpg" || ext == ".jpeg") return Kind::preview;
  return Kind::unknown;
}

// Packs the EXR's channels, pixel-interleaved, as 32-bit words: every channel is 4
// bytes (float or uint32), so one buffer holds them in their native formats.
std::vector<uint32_t> pack_exr(const Framebuffer& fb, OIIO::ImageSpec& spec) {
  std::vector<std::string> names = {"R", "G", "B", "A"};
  if (fb.aovs.z) names.push_back("Z");
  if (fb.aovs.n) names.insert(names.end(), {"N.X", "N.Y", "N.Z"});
  if (fb.aovs.p) names.insert(names.end(), {"P.X", "P.Y", "P.Z"});
  if (fb.aovs.id) names.push_back("id");
  spec = OIIO::ImageSpec(fb.width, fb.height, int(names.size()), OIIO::TypeDesc::FLOAT);
  spec.channelnames = names;
  spec.alpha_channel = 3;
  spec.z_channel = fb.aovs.z ? 4 : -1;
  if (fb.aovs.id) {
    spec.channelformats.assign(names.size(), OIIO::TypeDesc::FLOAT);
    spec.channelformats.back() = OIIO::TypeDesc::UINT32;
  }
  spec.attribute("compression", "zip");

  const size_t nc = names.size();
  std::vector<uint32_t> buf(fb.pixels() * nc);
  auto put = [](uint32_t* dst, float f) { std::memcpy(dst, &f, sizeof f); };
  for (size_t i = 0; i < fb.pixels(); ++i) {
    uint32_t* px = &buf[i * nc];
    size_t c = 0;
    for (; c < 4; ++c) put(px + c, fb.rgba[4 * i + c]);
    if (fb.aovs.z) put(px + c++, fb.z[i]);
    for (const auto* v : {fb.aovs.n ? &fb.normal : nullptr, fb.aovs.p ? &fb.position : nullptr}) {
      if (!v) continue;
      put(px + c++, (*v)[i].x);
      put(px + c++, (*v)[i].y);
      put(px + c++, (*v)[i].z);
    }
    if (fb.aovs.id) px[c++] = fb.id[i];
  }
  return buf;
}

std::vector<float> pack_preview(const Framebuffer& fb, OIIO::ImageSpec& spec) {
  spec = OIIO::ImageSpec(fb.width, fb.height, 3, OIIO::TypeDesc::UINT8);
  std::vector<float> buf(fb.pixels() * 3);
  for (size_t i = 0; i < fb.pixels(); ++i)
    for (size_t c = 0; c < 3; ++c) buf[3 * i + c] = srgb_encode(fb.rgba[4 * i + c]);
  return buf;
}

}  // namespace

float srgb_encode(float linear) {
  const float x = std::isfinite(linear) ? std::clamp(linear, 0.0f, 1.0f) : 0.0f;
  return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

bool is_supported_image_path(const std::string& path) { return kind_of(path) != Kind::unknown; }

void write_image(const std::string& path, const Framebuffer& fb) {
  const Kind kind = kind_of(path);
  if (kind == Kind::unknown)
    throw std::runtime_error(fmt::format("{}: unknown image format (use .exr, .png or .jpg)", path));

  OIIO::ImageSpec spec;
  std::vector<uint32_t> exr;
  std::vector<float> preview;
  const void* data = nullptr;
  OIIO::TypeDesc format;
  if (kind == Kind::exr) {
    exr = pack_exr(fb, spec);
    data = exr.data();
    format = fb.aovs.id ? OIIO::TypeDesc::UNKNOWN : OIIO::TypeDesc::FLOAT;  // UNKNOWN: native per channel
  } else {
    preview = pack_preview(fb, spec);
    data = preview.data();
    format = OIIO::TypeDesc::FLOAT;  // OIIO quantizes to the file's UINT8
  }

  // Temporary name in the same folder (so rename is atomic), keeping the extension so
  // OpenImageIO picks the format.
  const std::filesystem::path target(path);
  const std::filesystem::path tmp =
      target.parent_path() /
      fmt::format(".{}.tmp{}{}", target.stem().string(), ::getpid(), target.extension().string());
  auto out = OIIO::ImageOutput::create(tmp.string());
  if (!out) throw std::runtime_error(fmt::format("{}: {}", path, OIIO::geterror()));
  bool ok = out->open(tmp.string(), spec) && out->write_image(format, data);
  ok = out->close() && ok;
  if (!ok) {
    const std::string err = out->geterror();
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(fmt::format("{}: cannot write image: {}", path, err));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, target, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(fmt::format("{}: cannot rename the finished image into place", path));
  }
}

}  // namespace shadecast
