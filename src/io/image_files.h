// SPDX-License-Identifier: Apache-2.0
// Every image file a command writes from a frame or reads to judge, by format: EXR and
// PNG in the core (exr_file.h, png_file.h), JPEG output and PNG, JPEG or TIFF input
// through the image plugin (image_plugin.h), which is loaded on the first call that
// needs it and never otherwise.
#pragma once

#include <string>

#include "shadecast/io/image.h"
#include "io/image_file.h"
#include "io/image_view.h"
#include "io/image_plugin.h"
#include "shadecast/trace/framebuffer.h"

namespace shadecast {

// True when writing `path` (by extension) needs the plugin: a JPEG.
bool plugin_writes(const std::string& path);
// True when reading the file at `path` (by its magic number) needs the plugin: not an EXR.
bool plugin_reads(const std::string& path);

// `.exr`: the image as it is (channels, attributes, compression); `.png`, `.jpg`: its
// 8-bit sRGB preview at `exposure` stops (frame_image.h, preview_image; no attributes).
// Written whole or not at all.
void write_image(const std::string& path, const Image& image, ImagePlugin& plugin, double exposure = 0);
// The same from words where they lie (a framebuffer's arrays: io/frame_image.h, frame_view).
void write_image(const std::string& path, const ImageView& image, ImagePlugin& plugin, double exposure = 0);

// Another renderer's image for validate --image: an EXR read by the core, anything
// else by the plugin.
ImageFile read_image_file(const std::string& path, ImagePlugin& plugin);

// The same through this process's one ImagePlugin (looked for as the command line's
// is), for programs that have none of their own (tests, benchmarks): write_frame
// writes `fb` as `shadecast render -o path` does, without provenance.
ImagePlugin& process_image_plugin();
// Makes process_image_plugin() the plugin's code linked into this program (the tests
// and benchmarks link shadecast_images: src/image_plugin/image_functions.h).
void use_linked_image_plugin(const ImageFunctions& linked);
void write_frame(const std::string& path, const Framebuffer& fb, const std::string& compression = default_exr_compression);
ImageFile read_image_file(const std::string& path);

}  // namespace shadecast
