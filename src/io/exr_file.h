// SPDX-License-Identifier: Apache-2.0
// OpenEXR files, read and written in the core through OpenEXR's own library (Debian's
// libopenexr, 10 shared libraries, loaded in milliseconds; OpenImageIO would map ~260).
// One writer and one reader serve `render`, `--frames`, `--skip-existing`, `assemble`,
// the library's write_image and `validate --image` on an EXR. Errors throw
// std::runtime_error (InputError for a file that is not what it must be) naming the file.
#pragma once

#include <string>

#include "shadecast/io/image.h"
#include "io/image_file.h"
#include "io/image_view.h"

namespace shadecast {

// Written under a temporary name through base/atomic_file's CheckedFile (every write
// and the close checked) and renamed into place: scanlines in increasing y, the image's
// channels and attributes, its compression (none, rle, zips, zip or piz), compressed
// on OpenEXR's threads (one per core, started on the first compressed file), handed to
// the CheckedFile in OpenEXR's pieces, which it gathers into a few large writes.
// The view's words are read where they lie (a framebuffer's arrays: io/image_view.h).
void write_exr(const std::string& path, const Image& image);
void write_exr(const std::string& path, const ImageView& image);

// One of shadecast's own EXR files: the header, and the pixels when `pixels` is set.
// Refuses, before any pixel is allocated, a file that does not start with OpenEXR's
// magic number, whose display window does not start at (0, 0), whose data window is
// outside it or larger than max_image_side, with a channel neither float nor uint32 (no
// shadecast image has one) or subsampled; and, with `pixels`, one with a chunk missing
// or unreadable (a cut file).
Image read_exr(const std::string& path, bool pixels);

// Any single-part scanline or tiled EXR (another renderer's, for validate --image):
// R, G, B and A by name where the file names them, else the first three or four
// channels, converted to linear float (half included).
ImageFile read_exr_rgba(const std::string& path);

// True when the file at `path` starts with OpenEXR's magic number (0x762f3101).
bool has_exr_magic(const std::string& path);

}  // namespace shadecast
