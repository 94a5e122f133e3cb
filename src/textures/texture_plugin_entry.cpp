// The entry point of libshadecast-textures.so (texture_plugin.h): the OpenImageIO
// opener, built from the same source the tests link directly.
#include <cstring>

#include "shadecast/textures/texture_plugin.h"

extern "C" __attribute__((visibility("default"))) shadecast::TextureOpener shadecast_texture_opener(const char* abi) {
  return abi && std::strcmp(abi, shadecast::texture_plugin_abi()) == 0 ? &shadecast::open_oiio_textures : nullptr;
}
