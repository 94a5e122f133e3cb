#include "shadecast/io/exr_file.h"

#include <stdexcept>

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include "shadecast/base/atomic_file.h"
#include "shadecast/io/image_formats.h"

namespace shadecast {
namespace {

constexpr std::string_view attribute_prefix = "shadecast:";

}  // namespace

ExrImage read_exr(const std::string& path, bool pixels) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read image: {}", path, OIIO::geterror()));
  if (std::string(in->format_name()) != "openexr")
    throw std::runtime_error(fmt::format("{}: not an OpenEXR image (it is {})", path, in->format_name()));
  const OIIO::ImageSpec spec = in->spec();
  if (spec.full_x != 0 || spec.full_y != 0)
    throw std::runtime_error(fmt::format("{}: its display window does not start at (0, 0)", path));
  ExrImage image;
  image.full_width = spec.full_width;
  image.full_height = spec.full_height;
  image.x0 = spec.x;
  image.y0 = spec.y;
  image.width = spec.width;
  image.height = spec.height;
  for (int c = 0; c < spec.nchannels; ++c) {
    const OIIO::TypeDesc t = spec.channelformat(c);
    if (t != OIIO::TypeDesc::FLOAT && t != OIIO::TypeDesc::UINT32)
      throw std::runtime_error(fmt::format("{}: channel {} is {}, not float or uint32 (not a shadecast image)", path,
                                           spec.channelnames[size_t(c)], t.c_str()));
    image.channels.push_back(spec.channelnames[size_t(c)]);
    image.uint_channel.push_back(t == OIIO::TypeDesc::UINT32);
  }
  image.compression = spec.get_string_attribute("compression", default_exr_compression);
  for (const OIIO::ParamValue& p : spec.extra_attribs)
    if (p.type() == OIIO::TypeDesc::STRING && p.name().string().starts_with(attribute_prefix))
      image.attributes.push_back({p.name().string(), p.get_string()});
  if (pixels) {
    image.words.resize(image.pixels() * image.channels.size());
    // UNKNOWN: each channel in its own format, so a uint32 id keeps all its bits.
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UNKNOWN, image.words.data()))
      throw std::runtime_error(fmt::format("{}: cannot read image: {}", path, in->geterror()));
  }
  return image;
}

void write_exr(const std::string& path, const ExrImage& image) {
  if (image.words.size() != image.pixels() * image.channels.size() || image.uint_channel.size() != image.channels.size())
    throw std::invalid_argument(fmt::format("{}: write_exr: the pixels do not fit the header", path));
  OIIO::ImageSpec spec(image.width, image.height, int(image.channels.size()), OIIO::TypeDesc::FLOAT);
  spec.x = image.x0;
  spec.y = image.y0;
  spec.full_x = spec.full_y = 0;
  spec.full_width = image.full_width;
  spec.full_height = image.full_height;
  spec.channelnames = image.channels;
  bool any_uint = false;
  for (size_t c = 0; c < image.channels.size(); ++c) {
    spec.channelformats.push_back(image.uint_channel[c] ? OIIO::TypeDesc::UINT32 : OIIO::TypeDesc::FLOAT);
    any_uint = any_uint || image.uint_channel[c];
    if (image.channels[c] == "A") spec.alpha_channel = int(c);
    if (image.channels[c] == "Z") spec.z_channel = int(c);
  }
  if (!any_uint) spec.channelformats.clear();
  spec.attribute("compression", image.compression);
  for (const ImageAttribute& a : image.attributes) spec.attribute(a.name, a.value);
  write_atomically(path, [&](const std::string& tmp) {
    auto out = OIIO::ImageOutput::create(tmp);
    if (!out) throw std::runtime_error(fmt::format("{}: {}", path, OIIO::geterror()));
    const bool written = out->open(tmp, spec) && out->write_image(OIIO::TypeDesc::UNKNOWN, image.words.data());
    if (!out->close() || !written) throw std::runtime_error(fmt::format("{}: cannot write image: {}", path, out->geterror()));
  });
}

}  // namespace shadecast
