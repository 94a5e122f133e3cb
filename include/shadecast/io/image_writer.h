// The one way an image file is written (EXR, PNG, JPEG: render outputs, previews,
// sheets, heat maps). OpenImageIO encodes into memory (its IOVecOutput proxy), and
// base/atomic_file writes the bytes with every write and the close checked, then
// renames them into place. Encoding to memory is what makes every format safe on a
// full disk: OpenImageIO 2.4's PNG and JPEG writers do not report a failed fwrite or
// fclose, and libjpeg's default error_exit calls exit() from inside the library (it
// would leave the temporary file); a write to memory cannot fail that way. The cost
// is the encoded file held in memory once (render's memory estimate counts it).
// Used inside the image plugin only (it names OpenImageIO types).
#pragma once

#include <string>

#include <OpenImageIO/imageio.h>

namespace shadecast {

// Encodes `data` (pixels of `format`, laid out as `spec` says; spec.format is the
// file's) in the format of `path`'s extension and writes it atomically. Throws
// std::runtime_error naming `path` and OpenImageIO's or the system's reason.
void write_image_file(const std::string& path, const OIIO::ImageSpec& spec, OIIO::TypeDesc format, const void* data);

}  // namespace shadecast
