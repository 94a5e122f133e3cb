#include "shadecast/base/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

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

// The handlers found when ours was installed. The image plugin links its own copy of
// this file (its own table), and installs its handler after the executable's: each
// empties its table and then calls the one before it, the first re-raises.
struct sigaction previous_int {}, previous_term {};

void unlink_temporary_files(int sig) {
  for (Slot& s : live_files)
    if (s.state.load() == live_slot) ::unlink(s.path);
  const struct sigaction& before = sig == SIGINT ? previous_int : previous_term;
  if (!(before.sa_flags & SA_SIGINFO) && before.sa_handler != SIG_DFL && before.sa_handler != SIG_IGN &&
      before.sa_handler != unlink_temporary_files) {
    before.sa_handler(sig);
    return;
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace

std::string temporary_path_for(const std::string& path) {
  const std::filesystem::path target(path);
  return (target.parent_path() /
          fmt::format(".{}.tmp{}{}", target.stem().string(), ::getpid(), target.extension().string()))
      .string();
}

void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write) {
  const std::string tmp = temporary_path_for(path);
  const TemporaryFile live(tmp);
  std::error_code ec;
  try {
    write(tmp);
  } catch (...) {
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(fmt::format("{}: cannot rename the finished file into place ({})", path, ec.message()));
  }
}

CheckedFile::CheckedFile(const std::string& tmp, const std::string& path) : path_(path) {
  fd_ = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0) {
    failed_step_ = "open";
    error_ = errno;
    close_or_throw();
  }
}

CheckedFile::~CheckedFile() {
  if (fd_ >= 0) ::close(fd_);
}

void CheckedFile::write_at(const void* data, size_t size, size_t offset) {
  const char* p = static_cast<const char*>(data);
  while (size > 0 && !failed()) {
    const ssize_t n = ::pwrite(fd_, p, size, off_t(offset));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      failed_step_ = "write";
      error_ = n < 0 ? errno : ENOSPC;  // a 0-byte write makes no progress: the disk is full
      return;
    }
    p += n;
    size -= size_t(n);
    offset += size_t(n);
  }
}

void CheckedFile::close_or_throw() {
  // close reports what a network or quota-limited file system found only now.
  if (fd_ >= 0 && ::close(fd_) != 0 && !failed()) {
    failed_step_ = "close";
    error_ = errno;
  }
  fd_ = -1;
  if (failed())
    throw std::runtime_error(
        fmt::format("{}: cannot write the file: {} failed ({})", path_, failed_step_, std::strerror(error_)));
}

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
  const fs::path target(path);
  if (fs::is_directory(target, ec)) refuse("is a directory");
  for (const std::string& in : inputs)
    if (!in.empty() && fs::equivalent(target, in, ec)) refuse(fmt::format("is the input file {}", in));
  const fs::path tmp_name = fs::path(temporary_path_for(path)).filename();
  fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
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

void remove_temporary_files_on_signals() {
  static std::atomic<bool> installed{false};
  if (installed.exchange(true)) return;  // once per copy: a second would chain to itself
  struct sigaction sa {};
  sa.sa_handler = unlink_temporary_files;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, &previous_int);
  sigaction(SIGTERM, &sa, &previous_term);
}

}  // namespace shadecast
