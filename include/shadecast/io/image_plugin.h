// The image writers and the reader (OpenImageIO's side of shadecast: EXR and preview output, sheet
// layout, heat maps; reading another renderer's image; shadecast's own EXR parts read
// back and the assembled frame written) live in a plugin, libshadecast-images.so, that the command line
// starts loading on a second thread while the main thread parses the scene and its OBJ
// files. Debian's OpenImageIO pulls in about 260 shared libraries, and loading and
// relocating them took 0.37 s of every run before main() (bench/RESULTS.md, time to
// image); now the parse hides it. The plugin only encodes, composes and reads images: every
// frame, panel and error map is computed by the core and handed over as plain values.
// Tests and benchmarks link the same code directly (shadecast_images).
#pragma once

#include <future>
#include <string>
#include <vector>

#include "shadecast/io/exr_image.h"
#include "shadecast/io/image_reader.h"
#include "shadecast/io/sheet_image.h"
#include "shadecast/trace/framebuffer.h"

namespace shadecast {

struct ImageFunctions {
  void (*write_image)(const std::string& path, const Framebuffer& fb, const std::string& compression,
                      const ImageMetadata& metadata);  // image_io.h
  void (*write_sheet)(const std::string& path, const SheetImage& sheet);
  void (*write_heat_map)(const std::string& path, int width, int height, const std::vector<float>& error);
  ImageFile (*read_image)(const std::string& path);  // validate --image (image_reader.h)
  // render --skip-existing, assemble (exr_file.h)
  ExrImage (*read_exr)(const std::string& path, bool pixels);
  void (*write_exr)(const std::string& path, const ExrImage& image);
};

// The plugin's ABI: a hash the build computes from every header whose types cross the
// boundary (CMakeLists.txt, image_plugin_abi.h in the build folder). The executable and
// the plugin of one build agree; any other pairing is refused before a call is made.
const char* image_plugin_abi();

class ImagePlugin {
 public:
  ImagePlugin() = default;
  // For a shared library that holds the core (libshadecast.so: programs and the Python
  // module that link it): its own folder, where the plugin is looked for first.
  explicit ImagePlugin(std::string library_dir) : library_dir_(std::move(library_dir)) {}

  // Starts loading the plugin on a thread. It is looked for, in order: at
  // $SHADECAST_IMAGE_PLUGIN (a file); beside the library and in its shadecast/
  // folder, when one was named (the build folder; an installed prefix's lib/ and
  // lib/shadecast/); beside the executable (the build folder), in
  // ../lib/<arch>/shadecast/ from the executable (an installed prefix, wherever it
  // is), then in the library folder the build was configured to install into.
  void start();
  // Waits for the load; throws std::runtime_error naming every place tried if it failed.
  const ImageFunctions& get();

 private:
  std::string library_dir_;
  std::shared_future<const ImageFunctions*> loaded_;
};

}  // namespace shadecast

// The plugin's one exported symbol: the table, or null when `abi` is not its own.
extern "C" const shadecast::ImageFunctions* shadecast_image_functions(const char* abi);
