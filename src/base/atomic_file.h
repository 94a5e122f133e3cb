// SPDX-License-Identifier: Apache-2.0
// Writing a file so that it is either complete or absent: the content goes to a
// temporary file beside the target (same folder, so the rename is atomic; same
// extension, so format-by-extension writers such as OpenImageIO still work) and is
// renamed over the target only once written. A failed write leaves nothing behind,
// and neither does SIGINT, SIGTERM or SIGHUP: every live temporary file is in one
// registry that the signal handler empties before the signal ends the process. An
// output that is a symbolic link is written through it (the temporary file beside the
// link's target, renamed onto the target); one that is a device or a pipe is a stream,
// written in place.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace shadecast {

// Calls `write(temporary_path)`, which writes the whole file or throws; then renames
// the temporary file to `path`. On any failure the temporary file is removed and the
// error (std::runtime_error naming `path`) propagates. A signal caught while `write`
// runs (in a process that goes on after it: Python) fails the write as interrupted.
void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write);

// A file being written with every write(2) and the close(2) checked (a full disk, a
// quota, an I/O error). The first failure is kept, later writes do nothing, and
// close_or_throw() throws it (std::runtime_error naming `path` and the system's
// reason). A writer handed a CheckedFile never sees the failure itself: libjpeg's
// default error_exit ends the process on a failed write, and OpenImageIO's PNG writer
// ignores one.
//
// The writers hand over a scanline, a chunk header or a 4-byte count at a time (OpenEXR
// made ~20,000 write_at calls for a 1080p frame, each a pwrite); so write_at gathers
// pieces that follow one another into one buffer of write_piece bytes and the system
// sees one write(2) per buffer. A piece that does not follow (OpenEXR going back to fill
// in its line offset table) writes the buffer out first, so the bytes and their order
// on disk are the writer's; a piece as large as the buffer goes straight through.
// close_or_throw writes what is left before the close. A signal is still seen by the
// next write_at, a failure still kept and thrown by close_or_throw.
class CheckedFile {
 public:
  // The most bytes gathered before one write(2): large enough that the calls cost
  // nothing beside the copy into the page cache (bench/writes: 1 MiB pieces write a
  // 1080p frame as fast as 4 MiB ones), small enough to stay in the cache between the
  // writer's copy and the kernel's, and few fresh pages: the buffers are the process's,
  // reused file after file (a fresh 4 MiB a file was ~10 ms of page faults here).
  static constexpr size_t write_piece = size_t(1) << 20;

  // Opens `tmp` (write_atomically's temporary path) for writing; `path` is for messages.
  CheckedFile(const std::string& tmp, const std::string& path);
  // Without close_or_throw (a writer threw): the bytes still gathered are dropped, as
  // write_atomically removes the file.
  ~CheckedFile();
  CheckedFile(const CheckedFile&) = delete;
  CheckedFile& operator=(const CheckedFile&) = delete;

  void write_at(const void* data, size_t size, size_t offset);
  bool failed() const { return failed_step_ != nullptr; }
  void close_or_throw();

 private:
  void write_out();                                            // the gathered bytes, if any
  void write_through(const char* p, size_t size, size_t offset);  // the checked system calls

  int fd_ = -1;
  std::string path_;
  const char* failed_step_ = nullptr;
  int error_ = 0;
  unsigned signals_before_ = 0;
  bool stream_ = false;  // a pipe or terminal: written in order, never at an offset
  size_t streamed_ = 0;
  char* buffer_ = nullptr;  // write_piece bytes, taken from the process's spare buffers on the first gather
  size_t gathered_ = 0;     // bytes for [gathered_at_, gathered_at_ + gathered_) in buffer_, not yet written
  size_t gathered_at_ = 0;
};

// The write(2) and pwrite(2) calls every CheckedFile in this process has made (what the
// tests bound: a frame goes to disk in a few large pieces, not a call a scanline).
size_t checked_file_system_writes();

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

// An output of a command and the option that names it, for messages.
struct OutputPath {
  std::string path;
  const char* option;
};

// The one check of a command's outputs, before any work: each as check_output_path
// does against every input, and each against every other output, after following
// symbolic links ("-o x.exr --stats-json x.exr", "--json a.png --diff a.png", a link to
// another output). Devices and pipes are streams and may repeat. Throws InputError.
void check_outputs(const std::vector<OutputPath>& outputs, const std::vector<std::string>& inputs);

// Whether an output is a stream (a device, FIFO or terminal, after links; /dev/stdout):
// written in place, with no name of its own to judge by.
bool output_is_stream(const std::string& path);

// Installs the SIGINT / SIGTERM / SIGHUP handler that unlinks every live temporary
// file and then hands the signal to the handler it replaced, or lets it end the
// process as it would have (default action, re-raised). A signal the process inherited
// as ignored (nohup, `trap '' INT`) stays ignored. Not reset after the first signal
// (a Python session survives Ctrl-C). Async-signal-safe: the handler reads a fixed
// table, calls unlink(2) and bumps a lock-free counter.
void remove_temporary_files_on_signals();

// SIGXFSZ ignored (unless the process was given a handler for it): over `ulimit -f` a
// write fails with EFBIG, so the temporary file is removed and the limit said, instead
// of the signal ending the process with the file left behind.
void ignore_file_size_signal();

// How many of the signals above this copy's handler has seen (a render between tiles
// stops when it changes: api::render, the Python module).
unsigned signals_seen_count();

// For a front end whose own signal handlers run on its own thread, later than the
// signal (Python's, run by PyErr_CheckSignals). start_interruptible_work clears the last
// interruption and returns how many files write_atomically has renamed into place so
// far. interrupt_unless_committed runs `check` (those handlers; true when one raised)
// unless a file has been renamed into place since `since`, and if it returns true,
// interrupts as a watched signal does: a render stops between tiles
// (interrupted_by_front_end), a write fails before its rename, until the next start.
// Renames wait while `check` runs, so a check that interrupts leaves every output as it
// was. Returns whether it interrupted.
unsigned start_interruptible_work();
bool interrupt_unless_committed(const std::function<bool()>& check, unsigned since);
bool interrupted_by_front_end();

}  // namespace shadecast
