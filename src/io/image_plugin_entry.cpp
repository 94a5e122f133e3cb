// The entry point of libshadecast-images.so (image_plugin.h): a table of the image
// writers, built from the same sources the tests link directly.
#include <cstring>

#include "shadecast/io/exr_file.h"
#include "shadecast/base/atomic_file.h"
#include "shadecast/io/heat_map.h"
#include "shadecast/io/image_io.h"
#include "shadecast/io/image_plugin.h"
#include "shadecast/io/image_reader.h"

extern "C" __attribute__((visibility("default"))) const shadecast::ImageFunctions* shadecast_image_functions(
    const char* abi) {
  static const shadecast::ImageFunctions table{&shadecast::write_image, &shadecast::write_sheet,
                                               &shadecast::write_heat_map, &shadecast::read_image,
                                               &shadecast::read_exr,       &shadecast::write_exr};
  // The plugin writes its temporary files through its own copy of base/atomic_file:
  // its handler empties that table, then hands the signal on (atomic_file.h).
  static const bool cleanup = (shadecast::remove_temporary_files_on_signals(), true);
  (void)cleanup;
  return abi && std::strcmp(abi, shadecast::image_plugin_abi()) == 0 ? &table : nullptr;
}
