// SPDX-License-Identifier: Apache-2.0
#include "io/image_files.h"

#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "io/exr_file.h"
#include "io/frame_image.h"
#include "io/image_formats.h"
#include "io/png_file.h"

namespace shadecast {

bool plugin_writes(const std::string& path) { return image_kind(path) == ImageKind::jpeg; }
bool plugin_reads(const std::string& path) { return !has_exr_magic(path); }

void write_image(const std::string& path, const Image& image, ImagePlugin& plugin, double exposure) {
  if (image_kind(path) == ImageKind::exr) return write_exr(path, image);  // (its words checked against its header)
  write_image(path, view_of(image), plugin, exposure);
}

void write_image(const std::string& path, const ImageView& image, ImagePlugin& plugin, double exposure) {
  switch (image_kind(path)) {
    case ImageKind::exr: return write_exr(path, image);
    case ImageKind::png: return write_png(path, preview_image(image, exposure));
    case ImageKind::jpeg: return plugin.get().write_jpeg(path, preview_image(image, exposure));
    case ImageKind::unknown: break;
  }
  throw std::runtime_error(fmt::format("{}: unknown image format (use .exr, .png or .jpg)", path));
}

ImageFile read_image_file(const std::string& path, ImagePlugin& plugin) {
  return plugin_reads(path) ? plugin.get().read_image(path) : read_exr_rgba(path);
}

namespace {
std::unique_ptr<ImagePlugin>& process_plugin_slot() {
  static std::unique_ptr<ImagePlugin> plugin = std::make_unique<ImagePlugin>();
  return plugin;
}
}  // namespace

ImagePlugin& process_image_plugin() { return *process_plugin_slot(); }

void use_linked_image_plugin(const ImageFunctions& linked) {
  process_plugin_slot() = std::make_unique<ImagePlugin>(linked);
}

void write_frame(const std::string& path, const Framebuffer& fb, const std::string& compression) {
  write_image(path, frame_view(fb, {}, compression), process_image_plugin());
}

ImageFile read_image_file(const std::string& path) { return read_image_file(path, process_image_plugin()); }

}  // namespace shadecast
