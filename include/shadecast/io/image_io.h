// Writes a Framebuffer with OpenImageIO.
// - `.exr`: linear float RGBA, nothing clamped, plus the AOV channels the framebuffer
//   holds (Z, N.X N.Y N.Z, P.X P.Y P.Z as float, id as uint32) and its layers
//   (ambient.R/G/B, diffuse.*, specular.*, light.<name>.*), uncompressed unless asked.
// - `.png`, `.jpg`/`.jpeg`: an 8-bit preview, RGB clamped to [0, 1] and sRGB-encoded.
// The image is written to a temporary file beside the target and renamed over it, so a
// failed write never leaves a partial image behind. Errors throw std::runtime_error
// naming the file.
// `metadata`: string attributes of the EXR header (the provenance, io/provenance.h);
// previews carry none.
#pragma once

#include <string>
#include <vector>

#include "shadecast/trace/framebuffer.h"
#include "shadecast/io/exr_image.h"
#include "shadecast/io/image_formats.h"

namespace shadecast {

void write_image(const std::string& path, const Framebuffer& fb,
                 const std::string& compression = default_exr_compression, const ImageMetadata& metadata = {});


}  // namespace shadecast
