// SPDX-License-Identifier: Apache-2.0
#include "io/frame_image.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "io/camera_header.h"
#include "io/image_formats.h"
#include "scene/thp_buffer.h"

namespace shadecast {
namespace {

// The channel whose pixel 0 is word `offset` of an array of `stride` words a pixel (an
// empty frame's arrays may be null: no offset is applied to a null pointer).
ChannelWords words_at(const void* array, size_t offset, size_t stride) {
  return {array ? static_cast<const unsigned char*>(array) + 4 * offset : nullptr, stride};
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

ImageView frame_view(const Framebuffer& fb, const ImageMetadata& attributes, const std::string& compression) {
  static_assert(sizeof(Rgb) == 3 * sizeof(uint32_t) && sizeof(float) == sizeof(uint32_t));
  ImageView view;
  Image& image = view.header;
  image.full_width = fb.full_width;
  image.full_height = fb.full_height;
  image.x0 = fb.x0;
  image.y0 = fb.y0;
  image.width = fb.width;
  image.height = fb.height;
  image.compression = compression;
  image.attributes = attributes;
  if (fb.camera) image.matrices = camera_matrices(*fb.camera);

  for_each_channel(fb.aovs, fb.layer_set, fb.light_names, [&](std::string name, ChannelType type, ChannelOrigin o) {
    image.channels.push_back({std::move(name), type});
    if (o.array == ChannelOrigin::rgba) view.words.push_back(words_at(fb.rgba.data(), o.index, 4));
    else if (o.array == ChannelOrigin::layer)
      view.words.push_back(words_at(fb.layers.data(), 3 * o.index + size_t(o.component), 3 * fb.layer_set.count()));
    else
      view.words.push_back(words_at(fb.sampled_words(*o.info), size_t(o.component), size_t(o.info->components)));
  });
  return view;
}

Image frame_image(const Framebuffer& fb, const ImageMetadata& attributes, const std::string& compression) {
  ImageView view = frame_view(fb, attributes, compression);
  Image image = std::move(view.header);
  const size_t nc = view.words.size(), n = fb.pixels();
  obj::resize_faulted_in(image.words, n * nc);  // in huge pages, on every thread (scene/thp_buffer.h)
  for (size_t c = 0; c < nc; ++c) {
    const ChannelWords& s = view.words[c];
    uint32_t* out = image.words.data() + c;
    for (size_t i = 0; i < n; ++i) std::memcpy(out + i * nc, s.first + 4 * i * s.stride, 4);
  }
  return image;
}

uint8_t srgb8(float linear) {
  const float code = std::round(srgb_encode(linear) * 255.0f);
  return uint8_t(std::clamp(code, 0.0f, 255.0f));
}

PreviewImage preview_image(const ImageView& view, double exposure) {
  const Image& image = view.header;
  size_t rgb[3];
  for (int c = 0; c < 3; ++c) {
    const int k = image.channel_index(std::string(1, "RGB"[c]));
    if (k < 0 || image.channels[size_t(k)].type != ChannelType::float32)
      throw std::invalid_argument("preview_image: the image has no float R, G and B");
    rgb[c] = size_t(k);
  }
  PreviewImage p{image.width, image.height, std::vector<uint8_t>(image.pixels() * 3)};
  const Exposure exposed(exposure);  // the EXR keeps the unscaled values
  for (size_t i = 0; i < image.pixels(); ++i)
    for (size_t c = 0; c < 3; ++c) p.rgb[3 * i + c] = srgb8(exposed(std::bit_cast<float>(view.word(i, rgb[c]))));
  return p;
}

PreviewImage preview_image(const Image& image, double exposure) { return preview_image(view_of(image), exposure); }

}  // namespace shadecast
