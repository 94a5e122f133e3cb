// SPDX-License-Identifier: Apache-2.0
#include "base/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <mutex>
#include <stdexcept>
#include <unordered_map>

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/resource.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "base/huge_pages.h"
#include "shadecast/base/error.h"

namespace shadecast {
namespace {

// The live temporary files. A fixed table, so the signal handler reads it without
// allocating or locking: a slot is claimed (free -> writing), filled, then published
// (writing -> live); the handler unlinks only live slots. More live files than slots
// (never more than two at once in this program) are still written, only not covered.
constexpr int free_slot = 0, writing_slot = 1, live_slot = 2;
struct Slot {
  std::atomic<int> state{free_slot};
  char path[PATH_MAX + 1] = {};
};
Slot live_files[16];

class TemporaryFile {
 public:
  explicit TemporaryFile(const std::string& path) {
    if (path.size() > PATH_MAX) return;
    for (Slot& s : live_files) {
      int expected = free_slot;
      if (s.state.compare_exchange_strong(expected, writing_slot)) {
        std::memcpy(s.path, path.c_str(), path.size() + 1);
        s.state.store(live_slot);
        slot_ = &s;
        return;
      }
    }
  }
  ~TemporaryFile() {
    if (slot_) slot_->state.store(free_slot);
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

 private:
  Slot* slot_ = nullptr;
};

// The signals that end the process with its temporary files live: Ctrl-C, kill, and
// the terminal closing (nohup'd jobs aside). SIGXFSZ is not among them: it is ignored
// (ignore_file_size_signal), so the write fails with EFBIG and the normal error path
// removes the file and says the limit.
constexpr int cleanup_signals[] = {SIGINT, SIGTERM, SIGHUP};
constexpr size_t cleanup_signal_count = sizeof(cleanup_signals) / sizeof(cleanup_signals[0]);

// The handlers found when ours was installed. The image plugin links its own copy of
// this file (its own table), and installs its handler after the executable's: each
// empties its table and then calls the one before it, the first re-raises.
struct sigaction previous_action[cleanup_signal_count] = {};

// Signals seen by this copy's handler: a write that began before one and is still
// going (in a process whose own handler lets it go on, Python's) fails as interrupted
// instead of renaming an unlinked file. Lock-free, so the handler may touch it.
std::atomic<unsigned> signals_seen{0};
static_assert(std::atomic<unsigned>::is_always_lock_free);

// The renames of finished files, and the lock that a front end's own interruption
// (interrupt_unless_committed) and a rename take in turn: a write either sees the
// interruption before its rename or has renamed before the front end's check runs.
std::mutex commit_mutex;
unsigned committed = 0;  // under commit_mutex
// Set by interrupt_unless_committed, cleared by start_interruptible_work: sticky, so work
// that starts after the interruption (a write after the render) stops too.
std::atomic<bool> front_end_interrupted{false};

void unlink_temporary_files(int sig, siginfo_t* info, void* context) {
  for (Slot& s : live_files)
    if (s.state.load() == live_slot) ::unlink(s.path);
  signals_seen.fetch_add(1);
  size_t k = 0;
  while (k + 1 < cleanup_signal_count && cleanup_signals[k] != sig) ++k;
  const struct sigaction& before = previous_action[k];
  if (before.sa_flags & SA_SIGINFO) {
    if (before.sa_sigaction != unlink_temporary_files) return before.sa_sigaction(sig, info, context);
  } else if (before.sa_handler != SIG_DFL && before.sa_handler != SIG_IGN) {
    return before.sa_handler(sig);
  }
  // The default action, as if we had never been installed (the exit status says the
  // signal: 130 for SIGINT in a shell). The signal is blocked while we run, so it is
  // delivered as we return.
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

// Every CheckedFile's write(2) and pwrite(2) calls (checked_file_system_writes).
std::atomic<size_t> system_writes{0};

// The gather buffers of files no longer open, kept for the next file: a process writes
// its frames one after another, so one buffer (two when a Python thread writes beside
// another) serves them all, faulted in once. A plain array, never freed (a few MiB at
// most), so the buffers stay reachable to the end (LeakSanitizer scans globals).
std::mutex spare_mutex;
char* spare_buffers[4] = {};  // under spare_mutex: the first spare_count are kept buffers
size_t spare_count = 0;

char* take_buffer() {
  {
    const std::lock_guard lock(spare_mutex);
    if (spare_count > 0) return spare_buffers[--spare_count];
  }
  // One huge page (base/huge_pages.h): one fault where 1 MiB of 4 KiB pages was 256, a
  // quarter of a 640x400 frame's process's faults (~9 us each here).
  static_assert(CheckedFile::write_piece <= huge_page_bytes);
  return static_cast<char*>(map_huge_pages(huge_page_bytes));
}

void give_back_buffer(char* b) {
  if (!b) return;
  {
    const std::lock_guard lock(spare_mutex);
    if (spare_count < std::size(spare_buffers)) {
      spare_buffers[spare_count++] = b;
      return;
    }
  }
  ::munmap(b, huge_page_bytes);
}

// Keeps the errno of a failed call for the message built after the cleanup.
std::string reason(int error) { return std::strerror(error); }

// Where an output really goes: the path with every symbolic link followed, the last one
// included (a dangling link names the file to create). A device, FIFO or socket at the
// end is a stream, written in place.
struct OutputTarget {
  std::string path;
  bool stream = false;
  bool exists = false;
};

OutputTarget resolve_output(const std::string& path) {
  namespace fs = std::filesystem;
  // A process's own descriptors by name (`--stats-json /dev/stdout`): written in place
  // whatever they are, so a redirection to a file keeps the file the shell opened.
  for (const char* stream : {"/dev/stdout", "/dev/stderr", "/dev/fd/", "/proc/self/fd/"})
    if (path.rfind(stream, 0) == 0) return {path, true, true};
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode)) return {path, !S_ISDIR(st.st_mode), true};
    std::error_code ec;
    const fs::path real = fs::canonical(path, ec);
    return {ec ? path : real.string(), false, true};
  }
  fs::path p(path);
  for (int hops = 0; hops < 40; ++hops) {
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return {p.string(), false, false};
    std::error_code ec;
    const fs::path to = fs::read_symlink(p, ec);
    if (ec) return {p.string(), false, false};
    p = to.is_absolute() ? to : p.parent_path() / to;
  }
  throw std::runtime_error(fmt::format("{}: too many levels of symbolic links (a link loop?)", path));
}

std::string file_size_limit() {
  struct rlimit r {};
  if (::getrlimit(RLIMIT_FSIZE, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return {};
  return fmt::format("; the file size limit (ulimit -f) is {} bytes", uintmax_t(r.rlim_cur));
}

}  // namespace

std::string temporary_path_for(const std::string& path) {
  const std::filesystem::path target(path);
  return (target.parent_path() /
          fmt::format(".{}.tmp{}{}", target.stem().string(), ::getpid(), target.extension().string()))
      .string();
}

void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write) {
  const OutputTarget target = resolve_output(path);
  if (target.stream) {  // /dev/null, a terminal, a pipe: nothing to replace, nothing to clean up
    write(target.path);
    return;
  }
  // Through a symbolic link: the temporary file beside the link's target, renamed onto
  // it, so the link stays a link and the rename stays within one folder.
  const std::string tmp = temporary_path_for(target.path);
  const unsigned signals_before = signals_seen.load();
  const TemporaryFile live(tmp);
  std::error_code ec;
  try {
    write(tmp);
  } catch (...) {
    std::filesystem::remove(tmp, ec);
    throw;
  }
  const std::lock_guard commit(commit_mutex);
  if (signals_seen.load() != signals_before || front_end_interrupted.load()) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(fmt::format("{}: not written: interrupted by a signal", path));
  }
  if (::rename(tmp.c_str(), target.path.c_str()) != 0) {
    const int error = errno;  // before the cleanup, which may set its own
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(fmt::format("{}: cannot rename the finished file into place ({})", path, reason(error)));
  }
  ++committed;
}

CheckedFile::CheckedFile(const std::string& tmp, const std::string& path)
    : path_(path), signals_before_(signals_seen.load()) {
  fd_ = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0) {
    failed_step_ = "open";
    error_ = errno;
    close_or_throw();
  }
  // A pipe or terminal (write_atomically's stream) takes bytes in order only.
  stream_ = ::lseek(fd_, 0, SEEK_CUR) < 0 && errno == ESPIPE;
}

CheckedFile::~CheckedFile() {
  if (fd_ >= 0) ::close(fd_);
  give_back_buffer(buffer_);
}

void CheckedFile::write_at(const void* data, size_t size, size_t offset) {
  const char* p = static_cast<const char*>(data);
  if (!failed() && signals_seen.load() != signals_before_) {
    failed_step_ = "write";
    error_ = EINTR;  // a signal whose handler let the process go on (Python's): stop here
    return;
  }
  if (!failed() && stream_ && offset != streamed_ + gathered_) {
    failed_step_ = "seek";  // the format goes back to fill in a table: a stream cannot
    error_ = ESPIPE;
    return;
  }
  if (failed() || size == 0) return;
  if (gathered_ && offset != gathered_at_ + gathered_) write_out();  // a seek
  if (gathered_ + size > write_piece) write_out();
  if (size >= write_piece) return write_through(p, size, offset);
  if (!buffer_) buffer_ = take_buffer();
  if (!gathered_) gathered_at_ = offset;
  std::memcpy(buffer_ + gathered_, p, size);
  gathered_ += size;
}

void CheckedFile::write_out() {
  if (gathered_) write_through(buffer_, gathered_, gathered_at_);
  gathered_ = 0;
}

void CheckedFile::write_through(const char* p, size_t size, size_t offset) {
  while (size > 0 && !failed()) {
    system_writes.fetch_add(1, std::memory_order_relaxed);
    const ssize_t n = stream_ ? ::write(fd_, p, size) : ::pwrite(fd_, p, size, off_t(offset));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      failed_step_ = "write";
      error_ = n < 0 ? errno : ENOSPC;  // a 0-byte write makes no progress: the disk is full
      return;
    }
    p += n;
    size -= size_t(n);
    offset += size_t(n);
    if (stream_) streamed_ = offset;
  }
}

void CheckedFile::close_or_throw() {
  if (fd_ >= 0 && !failed()) write_out();
  gathered_ = 0;
  give_back_buffer(buffer_);
  buffer_ = nullptr;
  // close reports what a network or quota-limited file system found only now.
  if (fd_ >= 0 && ::close(fd_) != 0 && !failed()) {
    failed_step_ = "close";
    error_ = errno;
  }
  fd_ = -1;
  if (failed())
    throw std::runtime_error(fmt::format("{}: cannot write the file: {} failed ({}{})", path_, failed_step_,
                                         std::strerror(error_), error_ == EFBIG ? file_size_limit() : ""));
}

size_t checked_file_system_writes() { return system_writes.load(std::memory_order_relaxed); }

void write_bytes_atomically(const std::string& path, const void* data, size_t size) {
  write_atomically(path, [&](const std::string& tmp) {
    CheckedFile file(tmp, path);
    file.write_at(data, size, 0);
    file.close_or_throw();
  });
}

void check_output_path(const std::string& path, const char* option, const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  auto refuse = [&](const std::string& why) { throw InputError(fmt::format("{}: {}: {}", path, option, why)); };
  std::error_code ec;
  if (fs::is_directory(path, ec)) refuse("is a directory");
  for (const std::string& in : inputs)
    if (!in.empty() && fs::equivalent(path, in, ec)) refuse(fmt::format("is the input file {}", in));
  OutputTarget target;
  try {
    target = resolve_output(path);
  } catch (const std::runtime_error& e) {
    throw InputError(fmt::format("{}: {}", option, e.what()));
  }
  if (target.stream) {
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && S_ISSOCK(st.st_mode)) refuse("is a socket");
    return;  // a device or a pipe: written in place, nothing beside it
  }
  const fs::path real(target.path);
  // A link is written through, never replaced, so the folder its target names must be
  // there: creating folders at a link's far end would surprise, and finding it missing
  // only at the write lost the render (issue 33, family 10).
  if (target.path != path && !real.parent_path().empty() && !fs::is_directory(real.parent_path(), ec))
    refuse(fmt::format("is a symbolic link to {}, whose folder {} does not exist", target.path,
                       real.parent_path().string()));
  const fs::path tmp_name = fs::path(temporary_path_for(target.path)).filename();
  fs::path folder = real.parent_path().empty() ? fs::path(".") : real.parent_path();
  const long name_max = ::pathconf(fs::exists(folder, ec) ? folder.c_str() : ".", _PC_NAME_MAX);
  if (name_max > 0 && tmp_name.string().size() > size_t(name_max))
    refuse(fmt::format("the name is too long: its temporary file {} would be over the file system's {} bytes",
                       tmp_name.string(), name_max));
  // The nearest folder that exists: the rest is created before writing. A relative
  // path's last resort is the working folder ("out/x.exr" with no out/ yet).
  while (!fs::exists(folder, ec)) {
    const fs::path up = folder.parent_path();
    if (up == folder) break;
    folder = up.empty() ? fs::path(".") : up;
  }
  if (!fs::is_directory(folder, ec)) refuse(fmt::format("{} is not a folder", folder.string()));
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    refuse(fmt::format("cannot write in the folder {} ({})", folder.string(), std::strerror(errno)));
}

namespace {

// What identifies an output's file: its target with every link followed, made absolute
// and normal (for a file that does not exist yet, its folder's real path and its name).
std::string output_identity(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::weakly_canonical(resolve_output(path).path, ec);
  return ec ? std::filesystem::absolute(path, ec).lexically_normal().string() : p.string();
}

}  // namespace

bool output_is_stream(const std::string& path) {
  try {
    return resolve_output(path).stream;
  } catch (const std::runtime_error&) {
    return false;  // a link loop: refused by check_output_path
  }
}

void check_outputs(const std::vector<OutputPath>& outputs, const std::vector<std::string>& inputs) {
  std::unordered_map<std::string, size_t> seen;  // identity -> the first output of it
  for (size_t i = 0; i < outputs.size(); ++i) {
    const OutputPath& o = outputs[i];
    check_output_path(o.path, o.option, inputs);
    if (resolve_output(o.path).stream) continue;  // /dev/null twice loses nothing
    const auto [it, fresh] = seen.try_emplace(output_identity(o.path), i);
    if (!fresh) {
      const OutputPath& first = outputs[it->second];
      throw InputError(fmt::format("{}: {}: is the same file as {} {}: one output would replace the other", o.path,
                                   o.option, first.option, first.path));
    }
  }
}

void remove_temporary_files_on_signals() {
  static std::atomic<bool> installed{false};
  if (installed.exchange(true)) return;  // once per copy: a second would chain to itself
  struct sigaction sa {};
  sa.sa_sigaction = unlink_temporary_files;
  sigemptyset(&sa.sa_mask);
  // No SA_RESETHAND: a process that goes on after the signal (Python's KeyboardInterrupt)
  // keeps the cleanup for the next one. No SA_RESTART either: Python relies on a blocking
  // call returning EINTR to see Ctrl-C (time.sleep, input); our own reads and writes
  // retry on EINTR.
  sa.sa_flags = SA_SIGINFO | SA_ONSTACK;
  for (size_t k = 0; k < cleanup_signal_count; ++k) {
    struct sigaction current {};
    sigaction(cleanup_signals[k], nullptr, &current);
    // An ignored signal stays ignored: nohup, `trap '' INT`, a non-interactive shell's
    // background job asked for it not to end the process.
    if (!(current.sa_flags & SA_SIGINFO) && current.sa_handler == SIG_IGN) continue;
    sigaction(cleanup_signals[k], &sa, &previous_action[k]);
  }
}

void ignore_file_size_signal() {
  struct sigaction current {};
  sigaction(SIGXFSZ, nullptr, &current);
  if (!(current.sa_flags & SA_SIGINFO) && current.sa_handler == SIG_DFL) std::signal(SIGXFSZ, SIG_IGN);
}

unsigned signals_seen_count() { return signals_seen.load(); }

unsigned start_interruptible_work() {
  const std::lock_guard lock(commit_mutex);
  front_end_interrupted = false;
  return committed;
}

bool interrupt_unless_committed(const std::function<bool()>& check, unsigned since) {
  const std::lock_guard lock(commit_mutex);
  if (committed != since || !check()) return false;
  front_end_interrupted = true;
  signals_seen.fetch_add(1);  // as a watched signal: renders stop, writes fail before their rename
  return true;
}

bool interrupted_by_front_end() { return front_end_interrupted.load(); }

}  // namespace shadecast
