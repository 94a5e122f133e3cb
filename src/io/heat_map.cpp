#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <OpenImageIO/imagebufalgo.h>
#include <fmt/format.h>

#include "shadecast/base/atomic_file.h"
#include "shadecast/validate/validate.h"

// write_heat_map (validate.h) is kept apart from validate.cpp because it needs
// OpenImageIO, which lives in the image plugin (image_plugin.h).
namespace shadecast {

void write_heat_map(const ModeReport& r, const std::string& path) {
  OIIO::ImageBuf e(OIIO::ImageSpec(r.width, r.height, 1, OIIO::TypeDesc::FLOAT));
  std::vector<float> v(r.error.size());
  for (size_t i = 0; i < v.size(); ++i)  // log10 of 1e-8 .. 1e-4 (the default bound) onto 0 .. 1
    v[i] = r.error[i] < 0 ? 0.0f : std::clamp((std::log10(std::max(r.error[i], 1e-8f)) + 8.0f) / 4.0f, 0.0f, 1.0f);
  e.set_pixels(e.roi(), OIIO::TypeDesc::FLOAT, v.data());
  OIIO::ImageBuf map = OIIO::ImageBufAlgo::color_map(e, 0, "inferno");
  std::vector<float> px(size_t(r.width) * r.height * 3);
  map.get_pixels(map.roi(), OIIO::TypeDesc::FLOAT, px.data());
  for (size_t i = 0; i < r.error.size(); ++i)
    if (r.error[i] < 0) px[3 * i] = px[3 * i + 1] = px[3 * i + 2] = 0.18f;
  map.set_pixels(map.roi(), OIIO::TypeDesc::FLOAT, px.data());
  write_atomically(path, [&](const std::string& tmp) {
    if (!map.write(tmp, OIIO::TypeDesc::UINT8))
      throw std::runtime_error(fmt::format("{}: cannot write heat map: {}", path, map.geterror()));
  });
}

}  // namespace shadecast
