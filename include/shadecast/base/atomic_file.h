// Writing a file so that it is either complete or absent: the content goes to a
// temporary file beside the target (same folder, so the rename is atomic; same
// extension, so format-by-extension writers such as OpenImageIO still work) and is
// renamed over the target only once written. A failed write leaves nothing behind,
// and neither does SIGINT or SIGTERM: every live temporary file is in one registry
// that the signal handler empties before the signal ends the process.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace shadecast {

// Calls `write(temporary_path)`, which writes the whole file or throws; then renames
// the temporary file to `path`. On any failure the temporary file is removed and the
// error (std::runtime_error naming `path`) propagates.
void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write);

// A file being written with every write(2) and the close(2) checked (a full disk, a
// quota, an I/O error). The first failure is kept, later writes do nothing, and
// close_or_throw() throws it (std::runtime_error naming `path` and the system's
// reason). A writer handed a CheckedFile never sees the failure itself: libjpeg's
// default error_exit ends the process on a failed write, and OpenImageIO's PNG writer
// ignores one.
class CheckedFile {
 public:
  // Opens `tmp` (write_atomically's temporary path) for writing; `path` is for messages.
  CheckedFile(const std::string& tmp, const std::string& path);
  ~CheckedFile();
  CheckedFile(const CheckedFile&) = delete;
  CheckedFile& operator=(const CheckedFile&) = delete;

  void write_at(const void* data, size_t size, size_t offset);
  bool failed() const { return failed_step_ != nullptr; }
  void close_or_throw();

 private:
  int fd_ = -1;
  std::string path_;
  const char* failed_step_ = nullptr;
  int error_ = 0;
};

// Writes `size` bytes to `path` the same way, through a CheckedFile, so a short file
// never replaces a good one.
void write_bytes_atomically(const std::string& path, const void* data, size_t size);

// The temporary name write_atomically uses for `path` (hidden, beside it).
std::string temporary_path_for(const std::string& path);

// Checks, before any work, that `path` can be written as an output: not a directory,
// its folder (or the nearest folder that exists, when the rest is to be created) is a
// folder and writable, its temporary name fits the file system's name length, and it
// is none of `inputs` (the same file, under any name). Throws InputError naming `path`
// and `option` and saying why.
void check_output_path(const std::string& path, const char* option, const std::vector<std::string>& inputs = {});

// Installs the SIGINT / SIGTERM handler that unlinks every live temporary file and
// then lets the signal end the process as it would have (default action, re-raised).
// Async-signal-safe: the handler only reads a fixed table and calls unlink(2).
void remove_temporary_files_on_signals();

}  // namespace shadecast
