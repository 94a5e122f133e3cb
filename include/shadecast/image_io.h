// Writes a Framebuffer with OpenImageIO.
// - `.exr`: linear float RGBA, nothing clamped, plus the AOV channels the framebuffer
//   holds (Z, N.X N.Y N.Z, P.X P.Y P.Z as float, id as uint32) and its layers
//   (ambient.R/G/B, diffuse.*, specular.*, light.<name>.*), ZIP-compressed.
// - `.png`, `.jpg`/`.jpeg`: an 8-bit preview, RGB clamped to [0, 1] and sRGB-encoded.
// The image is written to a temporary file beside the target and renamed over it, so a
// failed write never leaves a partial image behind. Errors throw std::runtime_error
// naming the file.
#pragma once

#include <string>
#include <vector>

#include "shadecast/framebuffer.h"

namespace shadecast {

// EXR compression: one of exr_compressions(). The default is the one bench/time_to_image
// measured cheapest for a whole render (bench/RESULTS.md, docs/output.md).
inline constexpr const char* default_exr_compression = "zip";
void write_image(const std::string& path, const Framebuffer& fb,
                 const std::string& compression = default_exr_compression);
const std::vector<std::string>& exr_compressions();  // the lossless OpenEXR codecs

// True when `path` names a format write_image knows (by extension).
bool is_supported_image_path(const std::string& path);
bool ends_with_exr(const std::string& path);

// The sRGB transfer function (IEC 61966-2-1) for one linear value in [0, 1].
float srgb_encode(float linear);

}  // namespace shadecast
