// An EXR file as plain values, for the work that reads shadecast's own EXR files back:
// `render --skip-existing` reads a frame's header, `shadecast assemble` reads bands and
// writes the whole frame (io/band_assembly.h). The plugin (image_plugin.h) decodes and
// encodes it with OpenImageIO; the core checks and composes it without knowing
// OpenImageIO. Every channel is 4 bytes (float, or uint32 for `id`), so the pixels are
// one array of 32-bit words, copied bit for bit.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace shadecast {

// A named string attribute of an image's header (provenance: io/provenance.h).
struct ImageAttribute {
  std::string name, value;
  bool operator==(const ImageAttribute&) const = default;
};
using ImageMetadata = std::vector<ImageAttribute>;

struct ExrImage {
  int full_width = 0, full_height = 0;      // the display window, from (0, 0)
  int x0 = 0, y0 = 0, width = 0, height = 0;  // the data window (the pixels held)
  std::vector<std::string> channels;
  std::vector<bool> uint_channel;           // per channel: uint32 (else float)
  std::string compression;
  ImageMetadata attributes;                 // the string attributes named "shadecast:..."
  std::vector<uint32_t> words;              // pixel-interleaved; empty when only the header was read

  size_t pixels() const { return size_t(width) * size_t(height); }
};

}  // namespace shadecast
