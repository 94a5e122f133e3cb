// SPDX-License-Identifier: Apache-2.0
// A map file read into linear RGB float texels (texel_reader.h).
#include "textures/texel_reader.h"

#include <array>
#include <cmath>
#include <cstring>
#include <memory>

#include <OpenImageIO/imageio.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <fmt/format.h>

#include "base/exr_header_check.h"
#include "base/image_budget.h"
#include "base/muted_stderr.h"
#include "scene/scene.h"
#include "textures/mipmap.h"

namespace shadecast {
namespace {

double srgb_to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

// The linear value of every 8- or 16-bit code, computed once in double.
template <size_t N>
const std::vector<float>& srgb_table() {
  static const std::vector<float> table = [] {
    std::vector<float> t(N);
    for (size_t i = 0; i < N; ++i) t[i] = float(srgb_to_linear(double(i) / double(N - 1)));
    return t;
  }();
  return table;
}

// OpenImageIO's own messages (its "OIIO DEBUG:" lines), off: a decoder's error is
// reported once, by the caller.
void quiet_openimageio() {
  static const bool quiet = [] { return OIIO::attribute("debug", 0); }();
  (void)quiet;
}

// What a decoder recorded, on one line.
std::string decoder_error(OIIO::ImageInput& in) {
  return one_line(in.geterror(), "the decoder stopped short of the pixels its header claims");
}

enum class Stored { srgb8, srgb16, srgb_signed, linear };
Stored stored_as(OIIO::TypeDesc t) {
  switch (t.basetype) {
    case OIIO::TypeDesc::UINT8: return Stored::srgb8;
    case OIIO::TypeDesc::UINT16: return Stored::srgb16;
    case OIIO::TypeDesc::INT8:
    case OIIO::TypeDesc::INT16: return Stored::srgb_signed;
    default: return Stored::linear;
  }
}

// Grey read into the first third of `rgb`, spread to all three channels (from the
// back, so no value is overwritten before it is read).
template <class T>
void spread_grey(T* rgb, size_t texels) {
  for (size_t p = texels; p-- > 0;) rgb[3 * p] = rgb[3 * p + 1] = rgb[3 * p + 2] = rgb[p];
}

// The float texels' range (texel_reader.h): the first non-finite or too large value is
// the refusal; negative values are clamped at 0 and counted.
std::string check_range(TexelLevel& m, std::string& warning) {
  size_t negative = 0, first = 0;
  for (size_t i = 0; i < m.rgb.size(); ++i) {
    const float v = m.rgb[i];
    const size_t p = i / 3;
    const char channel = "RGB"[i % 3];
    if (!std::isfinite(v))
      return fmt::format("texel ({}, {}) {} is {}: a map's texels must be finite", p % size_t(m.width),
                         p / size_t(m.width), channel, v);
    if (double(v) > max_shading_value)
      return fmt::format("texel ({}, {}) {} is {:g}, beyond the {:.0e} that float shading can carry",
                         p % size_t(m.width), p / size_t(m.width), channel, v, max_shading_value);
    if (v < 0) {
      if (negative++ == 0) first = i;
      m.rgb[i] = 0;
    }
  }
  if (negative)
    warning = fmt::format("{} negative texel values (the first at texel ({}, {}) {}) clamped at 0: a reflectance "
                          "cannot be negative",
                          negative, first / 3 % size_t(m.width), first / 3 / size_t(m.width), "RGB"[first % 3]);
  return {};
}

}  // namespace

ReadMap read_map(const std::string& path) {
  quiet_openimageio();
  const MutedStderr muted;  // libpng's own "libpng error:" lines
  ReadMap out;
  // An EXR's header walked first (base/exr_header_check.h): OpenImageIO picks its reader
  // by content as well as by name, so the magic number decides, not the extension.
  out.error = exr_header_refusal(path);
  if (!out.error.empty()) return out;
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path);
  if (!in) {
    out.error = one_line(OIIO::geterror(), "the decoder cannot open it");
    return out;
  }
  const OIIO::ImageSpec spec = in->spec();
  const int nc = spec.nchannels;
  if (nc < 1 || spec.width < 1 || spec.height < 1) return ReadMap{{}, "no pixels", {}};
  if (spec.depth != 1) return ReadMap{{}, fmt::format("a volume image ({} slices); a map is one plane", spec.depth), {}};
  const Stored stored = stored_as(spec.format);
  const int k = nc >= 3 ? 3 : 1;  // the channels read: RGB, or grey
  const size_t code = stored == Stored::srgb8 ? 1 : stored == Stored::srgb16 ? 2 : 0;
  // Held at once: the codes read (8- and 16-bit files), the float base level and, later,
  // the smaller levels (a third of it).
  out.error = image_budget_refusal({uint64_t(spec.width), uint64_t(spec.height), 1, uint64_t(nc), uint64_t(k) * code + 16});
  if (!out.error.empty()) return out;
  const size_t texels = size_t(spec.width) * size_t(spec.height);
  TexelLevel& m = out.texels;
  m.rgb = TexelBuffer<float>(texels * 3);
  auto read = [&](OIIO::TypeDesc as, void* data) {
    if (in->read_image(0, 0, 0, k, as, data) && !in->has_error()) return true;
    out.error = decoder_error(*in);
    return false;
  };
  if (code) {
    // The codes, then each through the table.
    TexelBuffer<uint16_t> wide(code == 2 ? texels * 3 : 0);
    TexelBuffer<uint8_t> narrow(code == 1 ? texels * 3 : 0);
    if (!(code == 1 ? read(OIIO::TypeDesc::UINT8, narrow.data()) : read(OIIO::TypeDesc::UINT16, wide.data()))) {
      return ReadMap{{}, out.error, {}};
    }
    if (k == 1) code == 1 ? spread_grey(narrow.data(), texels) : spread_grey(wide.data(), texels);
    const float* table = (code == 1 ? srgb_table<256>() : srgb_table<65536>()).data();
    float* rgb = m.rgb.data();
    // In parallel: each value alone (the bits do not depend on the threads).
    tbb::parallel_for(tbb::blocked_range<size_t>(0, texels * 3, size_t(1) << 16), [&](const tbb::blocked_range<size_t>& r) {
      if (code == 1)
        for (size_t i = r.begin(); i < r.end(); ++i) rgb[i] = table[narrow[i]];
      else
        for (size_t i = r.begin(); i < r.end(); ++i) rgb[i] = table[wide[i]];
    });
  } else {
    if (!read(OIIO::TypeDesc::FLOAT, m.rgb.data())) return ReadMap{{}, out.error, {}};
    if (k == 1) spread_grey(m.rgb.data(), texels);
    if (stored == Stored::srgb_signed)
      for (size_t i = 0; i < texels * 3; ++i) m.rgb[i] = float(srgb_to_linear(m.rgb[i]));
  }
  in->close();
  m.width = spec.width, m.height = spec.height;
  if (!code) out.error = check_range(m, out.warning);
  if (!out.error.empty()) return ReadMap{{}, out.error, {}};
  return out;
}

}  // namespace shadecast
