#include "shadecast/io/image_io.h"

#include "shadecast/io/image_writer.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

namespace shadecast {
namespace {

// Packs the EXR's channels, pixel-interleaved, as 32-bit words: every channel is 4
// bytes (float or uint32), so one buffer holds them in their native formats.
std::vector<uint32_t> pack_exr(const Framebuffer& fb, OIIO::ImageSpec& spec, const std::string& compression,
                               const ImageMetadata& metadata) {
  std::vector<std::string> names = {"R", "G", "B", "A"};
  if (fb.aovs.z) names.push_back("Z");
  if (fb.aovs.n) names.insert(names.end(), {"N.X", "N.Y", "N.Z"});
  if (fb.aovs.p) names.insert(names.end(), {"P.X", "P.Y", "P.Z"});
  if (fb.aovs.id) names.push_back("id");
  if (fb.aovs.face) names.push_back("face");
  if (fb.aovs.uv) names.insert(names.end(), {"uv.U", "uv.V"});  // issue 23: the texture coordinate
  // Layers, in EXR's layer.channel naming so oiiotool and viewers list them as layers.
  std::vector<size_t> layer_slots;  // which of fb.layers each written layer is
  const char* terms[] = {"ambient", "diffuse", "specular"};
  const bool wanted[] = {fb.aovs.ambient, fb.aovs.diffuse, fb.aovs.specular};
  for (size_t t = 0; t < 3 && fb.layer_set.terms; ++t)
    if (wanted[t]) layer_slots.push_back(t);
  for (size_t l = 0; l < fb.layer_set.lights; ++l) layer_slots.push_back(fb.layer_set.light_offset() + l);
  for (size_t slot : layer_slots) {
    const std::string layer = slot < fb.layer_set.light_offset()
        ? terms[slot]
        : "light." + fb.light_names[slot - fb.layer_set.light_offset()];
    for (const char* c : {".R", ".G", ".B"}) names.push_back(layer + c);
  }
  spec = OIIO::ImageSpec(fb.width, fb.height, int(names.size()), OIIO::TypeDesc::FLOAT);
  // A crop (render --tile) keeps its place: data window at (x0, y0) of the full
  // display window, so oiiotool can assemble the parts.
  spec.x = fb.x0;
  spec.y = fb.y0;
  spec.full_x = 0;
  spec.full_y = 0;
  spec.full_width = fb.full_width;
  spec.full_height = fb.full_height;
  spec.channelnames = names;
  spec.alpha_channel = 3;
  spec.z_channel = fb.aovs.z ? 4 : -1;
  // The index channels are integers (uint32), the rest float.
  if (fb.aovs.id || fb.aovs.face) {
    spec.channelformats.assign(names.size(), OIIO::TypeDesc::FLOAT);
    for (size_t c = 0; c < names.size(); ++c)
      if (names[c] == "id" || names[c] == "face") spec.channelformats[c] = OIIO::TypeDesc::UINT32;
  }
  spec.attribute("compression", compression);
  for (const ImageAttribute& a : metadata) spec.attribute(a.name, a.value);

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
    if (fb.aovs.face) px[c++] = fb.face[i];
    if (fb.aovs.uv) {
      put(px + c++, fb.uv[2 * i]);
      put(px + c++, fb.uv[2 * i + 1]);
    }
    const Rgb* layers = fb.layers.data() + i * fb.layer_set.count();
    for (size_t slot : layer_slots) {
      put(px + c++, layers[slot].r);
      put(px + c++, layers[slot].g);
      put(px + c++, layers[slot].b);
    }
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

void write_image(const std::string& path, const Framebuffer& fb, const std::string& compression,
                 const ImageMetadata& metadata) {
  if (std::find(exr_compressions().begin(), exr_compressions().end(), compression) == exr_compressions().end())
    throw std::invalid_argument(fmt::format("unknown EXR compression \"{}\"", compression));
  const ImageKind kind = image_kind(path);
  if (kind == ImageKind::unknown)
    throw std::runtime_error(fmt::format("{}: unknown image format (use .exr, .png or .jpg)", path));

  OIIO::ImageSpec spec;
  std::vector<uint32_t> exr;
  std::vector<float> preview;
  const void* data = nullptr;
  OIIO::TypeDesc format;
  if (kind == ImageKind::exr) {
    exr = pack_exr(fb, spec, compression, metadata);
    data = exr.data();
    format = fb.aovs.id || fb.aovs.face ? OIIO::TypeDesc::UNKNOWN : OIIO::TypeDesc::FLOAT;  // UNKNOWN: native per channel
  } else {
    preview = pack_preview(fb, spec);
    data = preview.data();
    format = OIIO::TypeDesc::FLOAT;  // OIIO quantizes to the file's UINT8
  }

  write_image_file(path, spec, format, data);
}

}  // namespace shadecast
