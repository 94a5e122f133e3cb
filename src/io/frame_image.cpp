// SPDX-License-Identifier: Apache-2.0
#include "io/frame_image.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "io/camera_header.h"
#include "io/image_formats.h"
#include "scene/thp_buffer.h"

namespace shadecast {
namespace {

// Where a channel's values come from: the words of one framebuffer array, with the
// stride and offset of this channel in it.
struct ChannelSource {
  const unsigned char* words;  // read with memcpy: floats, uint32s and Rgbs alike
  size_t stride, offset;
};

void add_channel(Image& image, std::vector<ChannelSource>& sources, std::string name, ChannelType type,
                 ChannelSource source) {
  image.channels.push_back({std::move(name), type});
  sources.push_back(source);
}

// The layer k's words in the framebuffer's interleaved layers.
ChannelSource layer_source(const Framebuffer& fb, size_t layer, int component) {
  return {reinterpret_cast<const unsigned char*>(fb.layers.data()), 3 * fb.layer_set.count(), 3 * layer + size_t(component)};
}

// Every channel of a frame with `aovs` and `layers` in a scene of `light_names`, in the
// image's order: add(name, type, where) with where() the channel's source (rgba
// component, sampled AOV component, or layer component).
struct ChannelOrigin {
  enum { rgba, sampled, layer } array;
  const AovInfo* info;  // sampled only
  size_t index;         // the rgba component, the layer
  int component;
};
template <class Add>
void for_each_channel(const AovSet& aovs, const LayerSet& layers, const std::vector<std::string>& light_names, Add&& add) {
  const char* rgba_names[] = {"R", "G", "B", "A"};
  for (size_t c = 0; c < 4; ++c) add(rgba_names[c], ChannelType::float32, ChannelOrigin{ChannelOrigin::rgba, nullptr, c, 0});
  size_t term = 0;  // the terms' layers come first, in the table's order
  for (const AovInfo& info : aov_table) {
    if (info.kind == AovKind::sampled) {
      if (!(aovs.*info.flag)) continue;
      for (int c = 0; c < info.components; ++c)
        add(std::string(info.channel) + component_suffix(info, c), info.type,
            ChannelOrigin{ChannelOrigin::sampled, &info, 0, c});
    } else if (info.kind == AovKind::term && layers.terms) {
      const size_t layer = term++;
      if (!(aovs.*info.flag)) continue;
      for (int c = 0; c < 3; ++c)
        add(std::string(info.channel) + component_suffix(info, c), info.type,
            ChannelOrigin{ChannelOrigin::layer, nullptr, layer, c});
    } else if (info.kind == AovKind::lights) {
      for (size_t l = 0; l < layers.lights; ++l)
        for (int c = 0; c < 3; ++c)
          add(std::string(info.channel) + "." + light_names[l] + component_suffix(info, c), info.type,
              ChannelOrigin{ChannelOrigin::layer, nullptr, layers.light_offset() + l, c});
    }
  }
}

}  // namespace

std::vector<ImageChannel> frame_channels(const AovSet& aovs, const std::vector<std::string>& light_names) {
  std::vector<ImageChannel> channels;
  for_each_channel(aovs, layer_set(aovs, light_names.size()), light_names,
                   [&](std::string name, ChannelType type, ChannelOrigin) { channels.push_back({std::move(name), type}); });
  return channels;
}

Image frame_image(const Framebuffer& fb, const ImageMetadata& attributes, const std::string& compression) {
  static_assert(sizeof(Rgb) == 3 * sizeof(uint32_t) && sizeof(float) == sizeof(uint32_t));
  Image image;
  image.full_width = fb.full_width;
  image.full_height = fb.full_height;
  image.x0 = fb.x0;
  image.y0 = fb.y0;
  image.width = fb.width;
  image.height = fb.height;
  image.compression = compression;
  image.attributes = attributes;
  if (fb.camera) image.matrices = camera_matrices(*fb.camera);

  std::vector<ChannelSource> sources;
  const auto* rgba = reinterpret_cast<const unsigned char*>(fb.rgba.data());
  for_each_channel(fb.aovs, fb.layer_set, fb.light_names, [&](std::string name, ChannelType type, ChannelOrigin o) {
    ChannelSource source;
    if (o.array == ChannelOrigin::rgba) source = {rgba, 4, o.index};
    else if (o.array == ChannelOrigin::layer) source = layer_source(fb, o.index, o.component);
    else
      source = {static_cast<const unsigned char*>(fb.sampled_words(*o.info)), size_t(o.info->components),
                size_t(o.component)};
    add_channel(image, sources, std::move(name), type, source);
  });

  const size_t nc = sources.size(), n = fb.pixels();
  obj::resize_faulted_in(image.words, n * nc);  // in huge pages, on every thread (scene/thp_buffer.h)
  for (size_t c = 0; c < nc; ++c) {
    const ChannelSource& s = sources[c];
    uint32_t* out = image.words.data() + c;
    for (size_t i = 0; i < n; ++i) std::memcpy(out + i * nc, s.words + 4 * (i * s.stride + s.offset), 4);
  }
  return image;
}

uint8_t srgb8(float linear) {
  const float code = std::round(srgb_encode(linear) * 255.0f);
  return uint8_t(std::clamp(code, 0.0f, 255.0f));
}

PreviewImage preview_image(const Image& image, double exposure) {
  int rgb[3];
  for (int c = 0; c < 3; ++c) {
    rgb[c] = image.channel_index(std::string(1, "RGB"[c]));
    if (rgb[c] < 0 || image.channels[size_t(rgb[c])].type != ChannelType::float32)
      throw std::invalid_argument("preview_image: the image has no float R, G and B");
  }
  PreviewImage p{image.width, image.height, std::vector<uint8_t>(image.pixels() * 3)};
  const size_t nc = image.channels.size();
  const Exposure exposed(exposure);  // the EXR keeps the unscaled values
  for (size_t i = 0; i < image.pixels(); ++i)
    for (size_t c = 0; c < 3; ++c) {
      float v;
      std::memcpy(&v, &image.words[i * nc + size_t(rgb[c])], sizeof v);
      p.rgb[3 * i + c] = srgb8(exposed(v));
    }
  return p;
}

}  // namespace shadecast
