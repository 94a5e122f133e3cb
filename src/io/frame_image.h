// SPDX-License-Identifier: Apache-2.0
// The film's side of the image seam: a Framebuffer turned into the plain images the
// writers take (io/image.h), so that how AOVs become channels is decided here, once,
// from aov_table (scene/aovs.h), and no writer knows the renderer's types.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "io/image_view.h"
#include "shadecast/io/image.h"
#include "shadecast/trace/framebuffer.h"

namespace shadecast {

// The EXR image of a frame: R G B A (linear float, A = coverage), then each AOV the
// frame holds in aov_table's order: Z, N.X N.Y N.Z, P.X P.Y P.Z, id, face, and the
// layers ambient.R/G/B, diffuse.*, specular.*, light.<name>.* (EXR's layer.channel
// naming, so viewers list them as layers). A crop keeps its data window in the full
// display window. The words are the framebuffer's bits, unchanged. The frame's camera, if
// it has one, becomes the worldToCamera and worldToNDC matrices (io/camera_header.h).
Image frame_image(const Framebuffer& fb, const ImageMetadata& attributes = {},
                  const std::string& compression = default_exr_compression);
// The same image as a view of the framebuffer's own arrays (valid while `fb` lives and
// is unchanged): what a render writes, with no copy of the words (io/image_view.h).
ImageView frame_view(const Framebuffer& fb, const ImageMetadata& attributes = {},
                     const std::string& compression = default_exr_compression);

// The channels frame_image gives a frame with `aovs` in a scene of `light_names`, in its
// order, from aov_table alone (what --skip-existing expects an existing frame to hold).
std::vector<ImageChannel> frame_channels(const AovSet& aovs, const std::vector<std::string>& light_names);

// --exposure's bound in stops: 2^64 takes the least positive float past 1 and 2^-64 the
// largest finite one below one code, so a larger |EV| changes no preview.
inline constexpr int max_exposure_stops = 64;
inline bool exposure_in_range(double stops) { return std::isfinite(stops) && std::abs(stops) <= max_exposure_stops; }

// A linear value at `stops` of exposure, as every preview encodes it (the command line's
// --exposure, the library's to_srgb8, Python's to_srgb): times float(2^EV), exact in
// float for whole stops, rounded once before the transfer curve; 0 stops leaves the
// value as it is, bit for bit.
struct Exposure {
  explicit Exposure(double stops) : stops(stops), scale(float(std::exp2(stops))) {}
  float operator()(float v) const { return stops == 0 ? v : v * scale; }
  double stops;
  float scale;
};

// The preview of an image: its R, G and B channels times 2^exposure (`--exposure EV`,
// a photographer's stops; 0 leaves the values as they are, bit for bit), clamped to
// [0, 1], sRGB-encoded (image_formats.h, srgb_encode) and rounded to 8 bits (srgb8).
// Throws std::invalid_argument for an image without float R, G and B.
PreviewImage preview_image(const ImageView& image, double exposure = 0);
PreviewImage preview_image(const Image& image, double exposure = 0);

// One linear value as an 8-bit sRGB code: round(255 * srgb_encode(v)), to nearest with
// halves away from zero, as OpenImageIO's float-to-uint8 conversion rounds (so the
// previews keep the bits they had when OpenImageIO quantised them).
uint8_t srgb8(float linear);

}  // namespace shadecast
