// SPDX-License-Identifier: Apache-2.0
#include "job/frame_output.h"

#include <filesystem>

#include "io/frame_image.h"
#include "io/image_files.h"

namespace shadecast {

void make_parent(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
}

void write_frame(const FrameJob& f, const Framebuffer& fb, const ImageMetadata& provenance,
                 const std::string& compression, ImagePlugin& images, double exposure) {
  const ImageView image = frame_view(fb, provenance, compression);  // no copy of the words
  make_parent(f.output);
  write_image(f.output, image, images, exposure);
  if (!f.preview.empty()) {
    make_parent(f.preview);
    write_image(f.preview, image, images, exposure);
  }
}

}  // namespace shadecast
