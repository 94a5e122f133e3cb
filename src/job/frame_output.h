// SPDX-License-Identifier: Apache-2.0
// A rendered frame written where its job says: the image (EXR, PNG or JPEG by the name)
// and the preview beside it, each whole or not at all, the folders made.
#pragma once

#include <string>

#include "io/image_plugin.h"
#include "job/render_job.h"
#include "shadecast/trace/framebuffer.h"

namespace shadecast {

// The frame's image, with `provenance` in its header, to f.output and f.preview; a PNG
// or JPEG among them at `exposure` stops (io/image_files.h), an EXR as rendered.
void write_frame(const FrameJob& f, const Framebuffer& fb, const ImageMetadata& provenance,
                 const std::string& compression, ImagePlugin& images, double exposure = 0);

// Makes the folder `path` goes in, if it has one.
void make_parent(const std::string& path);

}  // namespace shadecast
