#include "shadecast/base/atomic_file.h"

#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>
#include <unistd.h>

namespace shadecast {

void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write) {
  const std::filesystem::path target(path);
  const std::filesystem::path tmp =
      target.parent_path() /
      fmt::format(".{}.tmp{}{}", target.stem().string(), ::getpid(), target.extension().string());
  std::error_code ec;
  try {
    write(tmp.string());
  } catch (...) {
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::filesystem::rename(tmp, target, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(fmt::format("{}: cannot rename the finished file into place", path));
  }
}

}  // namespace shadecast
