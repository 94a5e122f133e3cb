// The image writers (OpenImageIO's side of shadecast: EXR and preview output, sheets,
// heat maps) live in a plugin, libshadecast-images.so, that the command line loads on
// a second thread while the main thread parses the scene and its OBJ files. Debian's
// OpenImageIO pulls in about 260 shared libraries, and loading and relocating them
// took 0.37 s of every run before main() (bench/RESULTS.md, time to image); now the
// parse hides it. Tests and benchmarks link the same code directly (shadecast_images).
#pragma once

#include <future>
#include <string>
#include <vector>

#include "shadecast/trace/framebuffer.h"
#include "shadecast/scene/scene.h"
#include "shadecast/validate/sheet.h"
#include "shadecast/validate/validate.h"

namespace shadecast {

struct ImageFunctions {
  void (*write_image)(const std::string& path, const Framebuffer& fb, const std::string& compression);
  std::vector<SheetPanel> (*make_sheet)(Scene& scene, const SheetOptions& options, const std::string& path);
  void (*write_heat_map)(const ModeReport& report, const std::string& path);
};

// Bumped whenever ImageFunctions or a type it passes changes: the executable refuses a
// plugin of another version rather than call it with the wrong layout.
inline constexpr int image_plugin_version = 1;

class ImagePlugin {
 public:
  // Starts loading the plugin from the executable's own folder, on a thread.
  void start();
  // Waits for the load; throws std::runtime_error naming the library if it failed.
  const ImageFunctions& get();

 private:
  std::shared_future<const ImageFunctions*> loaded_;
};

}  // namespace shadecast

// The plugin's one exported symbol.
extern "C" const shadecast::ImageFunctions* shadecast_image_functions(int version);
