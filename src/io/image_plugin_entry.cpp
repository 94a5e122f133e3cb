// The entry point of libshadecast-images.so (image_plugin.h): a table of the image
// writers, built from the same sources the tests link directly.
#include "shadecast/io/image_io.h"
#include "shadecast/io/image_plugin.h"

extern "C" __attribute__((visibility("default"))) const shadecast::ImageFunctions* shadecast_image_functions(
    int version) {
  static const shadecast::ImageFunctions table{&shadecast::write_image, &shadecast::make_sheet,
                                               &shadecast::write_heat_map};
  return version == shadecast::image_plugin_version ? &table : nullptr;
}
