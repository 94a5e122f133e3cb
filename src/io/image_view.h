// SPDX-License-Identifier: Apache-2.0
// An image whose channels' 32-bit words lie wherever they already are: what the EXR and
// PNG writers read. Each channel is a first word and a stride (words from one pixel to
// the next; rows follow one another, `width` pixels each). An Image's interleaved words
// are one such layout (view_of); a framebuffer's own arrays are another (frame_view,
// io/frame_image.h), so a render's EXR goes to the file from the arrays the frame
// filled, through OpenEXR's strided slices, with no interleaved copy: at 1080p that copy
// was 33 MB of fresh pages, ~10 us a 4 KiB page on this project's virtual machines
// (bench/RESULTS.md, "Issue 34 items 5/6").
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "shadecast/io/image.h"

namespace shadecast {

struct ChannelWords {
  const unsigned char* first = nullptr;  // pixel 0's word (read with memcpy: floats and uint32s alike)
  size_t stride = 1;                     // words from one pixel's to the next's
};

struct ImageView {
  Image header;                      // everything but the pixels (header.words is empty)
  std::vector<ChannelWords> words;   // one per header.channels, in their order

  uint32_t word(size_t pixel, size_t channel) const {
    uint32_t w;
    std::memcpy(&w, words[channel].first + 4 * pixel * words[channel].stride, 4);
    return w;
  }
};

// The view of an image's own interleaved words (valid while `image` lives).
inline ImageView view_of(const Image& image) {
  ImageView v;
  v.header.full_width = image.full_width;
  v.header.full_height = image.full_height;
  v.header.x0 = image.x0;
  v.header.y0 = image.y0;
  v.header.width = image.width;
  v.header.height = image.height;
  v.header.channels = image.channels;
  v.header.compression = image.compression;
  v.header.attributes = image.attributes;
  v.header.matrices = image.matrices;
  const size_t nc = image.channels.size();
  const auto* first = reinterpret_cast<const unsigned char*>(image.words.data());
  for (size_t c = 0; c < nc; ++c) v.words.push_back({first ? first + 4 * c : nullptr, nc});  // (no pixels: null)
  return v;
}

}  // namespace shadecast
