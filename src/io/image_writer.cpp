#include "shadecast/io/image_writer.h"

#include <stdexcept>
#include <vector>

#include <OpenImageIO/filesystem.h>
#include <fmt/format.h>

#include "shadecast/base/atomic_file.h"

namespace shadecast {

void write_image_file(const std::string& path, const OIIO::ImageSpec& spec, OIIO::TypeDesc format, const void* data) {
  std::vector<unsigned char> bytes;
  {
    OIIO::Filesystem::IOVecOutput memory(bytes);
    auto out = OIIO::ImageOutput::create(path);
    if (!out) throw std::runtime_error(fmt::format("{}: {}", path, OIIO::geterror()));
    if (!out->supports("ioproxy"))
      throw std::runtime_error(fmt::format("{}: OpenImageIO's {} writer cannot encode to memory", path, out->format_name()));
    OIIO::ImageSpec to_memory = spec;
    void* proxy = &memory;
    to_memory.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
    bool ok = out->open(path, to_memory) && out->write_image(format, data);
    ok = out->close() && ok;
    if (!ok) throw std::runtime_error(fmt::format("{}: cannot encode the image: {}", path, out->geterror()));
  }
  write_bytes_atomically(path, bytes.data(), bytes.size());
}

}  // namespace shadecast
