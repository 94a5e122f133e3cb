// SPDX-License-Identifier: Apache-2.0
#include "foreign_reader.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include "base/image_budget.h"
#include "base/muted_stderr.h"
#include "io/image_formats.h"

namespace shadecast {
namespace {

// The formats read here, by their magic numbers (PNG: ISO 15948 5.2; JPEG: the SOI
// marker and the next marker's FF; TIFF: its byte-order mark and 42, or 43 for BigTIFF).
struct Magic {
  const char* format;  // OpenImageIO's name for its reader
  std::string_view bytes;
};
constexpr Magic magics[] = {
    {"png", std::string_view("\x89PNG\r\n\x1a\n", 8)},
    {"jpeg", std::string_view("\xff\xd8\xff", 3)},
    {"tiff", std::string_view("II*\0", 4)},
    {"tiff", std::string_view("MM\0*", 4)},
    {"tiff", std::string_view("II+\0", 4)},
    {"tiff", std::string_view("MM\0+", 4)},
};

const char* format_by_magic(const std::string& path) {
  char head[8] = {};
  std::ifstream file(path, std::ios::binary);
  file.read(head, sizeof head);
  const size_t got = size_t(file.gcount());
  for (const Magic& m : magics)
    if (got >= m.bytes.size() && std::memcmp(head, m.bytes.data(), m.bytes.size()) == 0) return m.format;
  return nullptr;
}

// What the decoder recorded, on one line.
std::string decoder_error(OIIO::ImageInput& in) {
  return one_line(in.geterror(), "the decoder stopped short of the pixels its header claims");
}

}  // namespace

ImageFile read_image(const std::string& path) {
  const char* format = format_by_magic(path);
  if (!format)
    throw std::runtime_error(
        fmt::format("{}: not an image shadecast reads (no EXR, PNG, JPEG or TIFF magic number at its start)", path));
  // OpenImageIO's "OIIO DEBUG:" lines and libpng's own "libpng error:" lines stay
  // quiet: the decoder's error is thrown once, naming the file.
  static const bool quiet = OIIO::attribute("debug", 0);
  (void)quiet;
  const MutedStderr muted;
  auto in = OIIO::ImageInput::create(format);
  OIIO::ImageSpec opened;
  if (!in || !in->open(path, opened))
    throw std::runtime_error(fmt::format("{}: cannot read image: {}", path,
                                         one_line(in ? in->geterror() : OIIO::geterror(), "the decoder cannot open it")));
  const OIIO::ImageSpec spec = in->spec();
  ImageFile f;
  f.width = spec.width;
  f.height = spec.height;
  f.channels = spec.nchannels;
  f.format = in->format_name();
  f.jpeg = f.format == "jpeg";
  f.is_float = spec.format.basetype == OIIO::TypeDesc::FLOAT || spec.format.basetype == OIIO::TypeDesc::HALF ||
               spec.format.basetype == OIIO::TypeDesc::DOUBLE;
  f.bits = int(spec.format.size()) * 8;
  f.srgb_decoded = !f.is_float;
  if (f.channels < 3) {
    in->close();
    return f;
  }
  // R, G, B and A by name where the file names them (an EXR with AOV channels), else
  // the first three or four channels.
  int index[4] = {spec.channelindex("R"), spec.channelindex("G"), spec.channelindex("B"), spec.channelindex("A")};
  if (index[0] < 0 || index[1] < 0 || index[2] < 0) {
    index[0] = 0, index[1] = 1, index[2] = 2;
    index[3] = f.channels >= 4 ? 3 : -1;
  }
  if (index[3] < 0 && spec.alpha_channel >= 0) index[3] = spec.alpha_channel;
  f.has_alpha = index[3] >= 0;
  // Sized before it is decoded (base/image_budget.h): the float channels and the RGBA
  // are held at once. A forged JPEG header claiming 65500 x 65500 was "out of memory".
  const std::string too_large = image_budget_refusal(
      {uint64_t(f.width), uint64_t(f.height), uint64_t(std::max(spec.depth, 1)), uint64_t(f.channels),
       (uint64_t(f.channels) + 4) * sizeof(float)});
  if (!too_large.empty()) throw std::runtime_error(fmt::format("{}: {}", path, too_large));
  if (spec.depth != 1) throw std::runtime_error(fmt::format("{}: a volume image ({} slices)", path, spec.depth));
  const size_t nc = size_t(f.channels);
  std::vector<float> px(size_t(f.width) * size_t(f.height) * nc);
  // Any error the decoder records refuses the image: its JPEG reader fills a truncated
  // file's missing rows, records the error and still answers true.
  const bool ok = in->read_image(0, 0, 0, f.channels, OIIO::TypeDesc::FLOAT, px.data()) && !in->has_error();
  const std::string err = ok ? "" : decoder_error(*in);
  in->close();
  if (!ok) throw std::runtime_error(fmt::format("{}: cannot read image: {}", path, err));
  f.rgba.assign(size_t(f.width) * size_t(f.height) * 4, 1.0f);
  for (size_t i = 0; i < size_t(f.width) * size_t(f.height); ++i) {
    for (size_t c = 0; c < 3; ++c) {
      const float v = px[i * nc + size_t(index[c])];
      f.rgba[4 * i + c] = f.srgb_decoded ? srgb_decode(v) : v;
    }
    if (f.has_alpha) f.rgba[4 * i + 3] = px[i * nc + size_t(index[3])];
  }
  return f;
}

}  // namespace shadecast
