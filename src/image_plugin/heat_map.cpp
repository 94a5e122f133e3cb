#include "heat_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <OpenImageIO/imagebufalgo.h>
#include <fmt/format.h>

#include "oiio_writer.h"

namespace shadecast {

void write_heat_map(const std::string& path, int width, int height, const std::vector<float>& error) {
  if (error.size() != size_t(width) * size_t(height))
    throw std::invalid_argument(fmt::format("{}: heat map of {} values for {} x {} pixels", path, error.size(), width,
                                            height));
  OIIO::ImageBuf e(OIIO::ImageSpec(width, height, 1, OIIO::TypeDesc::FLOAT));
  std::vector<float> v(error.size());
  for (size_t i = 0; i < v.size(); ++i)  // log10 of 1e-8 .. 1e-4 (the default bound) onto 0 .. 1
    v[i] = error[i] < 0 ? 0.0f : std::clamp((std::log10(std::max(error[i], 1e-8f)) + 8.0f) / 4.0f, 0.0f, 1.0f);
  e.set_pixels(e.roi(), OIIO::TypeDesc::FLOAT, v.data());
  OIIO::ImageBuf map = OIIO::ImageBufAlgo::color_map(e, 0, "inferno");
  std::vector<float> px(size_t(width) * height * 3);
  map.get_pixels(map.roi(), OIIO::TypeDesc::FLOAT, px.data());
  for (size_t i = 0; i < error.size(); ++i)
    if (error[i] < 0) px[3 * i] = px[3 * i + 1] = px[3 * i + 2] = 0.18f;
  write_image_file(path, OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::UINT8), OIIO::TypeDesc::FLOAT, px.data());
}

}  // namespace shadecast
