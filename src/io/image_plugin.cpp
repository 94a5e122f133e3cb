#include "shadecast/io/image_plugin.h"

#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

namespace shadecast {
namespace {

// Beside the executable: build/shadecast and build/libshadecast-images.so.
std::string plugin_path() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ((ec ? std::filesystem::path(".") : exe.parent_path()) / "libshadecast-images.so").string();
}

const ImageFunctions* load() {
  const std::string path = plugin_path();
  // RTLD_LOCAL: the plugin's own copy of the core stays its own.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw std::runtime_error(fmt::format("cannot load the image writers: {}", dlerror()));
  using Entry = const ImageFunctions* (*)(int);
  const auto entry = reinterpret_cast<Entry>(dlsym(handle, "shadecast_image_functions"));
  if (!entry) throw std::runtime_error(fmt::format("{}: not a shadecast image plugin", path));
  const ImageFunctions* table = entry(image_plugin_version);
  if (!table)
    throw std::runtime_error(
        fmt::format("{}: a different shadecast version's plugin (rebuild: it must match the executable)", path));
  return table;  // never unloaded: the process ends first
}

}  // namespace

void ImagePlugin::start() {
  if (!loaded_.valid()) loaded_ = std::async(std::launch::async, load).share();
}

const ImageFunctions& ImagePlugin::get() {
  start();
  return *loaded_.get();
}

}  // namespace shadecast
