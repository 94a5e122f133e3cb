// Reading and writing an ExrImage (exr_image.h) with OpenImageIO: the plugin's side of
// `render --skip-existing` and `shadecast assemble`. Errors throw std::runtime_error
// naming the file.
#pragma once

#include <string>

#include "shadecast/io/exr_image.h"

namespace shadecast {

// The header, and the pixels when `pixels` is set. Refuses a file that is not an
// OpenEXR image, whose display window does not start at (0, 0), or with a channel that
// is neither float nor uint32 (no shadecast image has one).
ExrImage read_exr(const std::string& path, bool pixels);

// Written under a temporary name and renamed into place (base/atomic_file.h), with the
// image's attributes and compression.
void write_exr(const std::string& path, const ExrImage& image);

}  // namespace shadecast
