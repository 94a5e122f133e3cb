// Writing a file so that it is either complete or absent: the content goes to a
// temporary file beside the target (same folder, so the rename is atomic; same
// extension, so format-by-extension writers such as OpenImageIO still work) and is
// renamed over the target only once written. A failed write leaves nothing behind.
#pragma once

#include <functional>
#include <string>

namespace shadecast {

// Calls `write(temporary_path)`, which writes the whole file or throws; then renames
// the temporary file to `path`. On any failure the temporary file is removed and the
// error (std::runtime_error naming `path`) propagates.
void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write);

}  // namespace shadecast
