#include "shadecast/cli/progress.h"

#include <chrono>
#include <cstdio>
#include <string>

#include <unistd.h>

namespace shadecast::cli {

Progress::Progress(bool enabled) : enabled_(enabled && ::isatty(2)) {
  if (enabled_) thread_ = std::thread([this] { run(); });
}

Progress::~Progress() { finish(); }

void Progress::update(size_t done, size_t total) {
  done_.store(done, std::memory_order_relaxed);
  total_.store(total, std::memory_order_relaxed);
}

void Progress::finish() {
  if (!thread_.joinable()) return;
  stop_ = true;
  thread_.join();
  if (shown_) std::fputs("\r\033[K", stderr);
}

void Progress::run() {
  const auto t0 = std::chrono::steady_clock::now();
  while (!stop_) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const size_t total = total_.load();
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (stop_ || total == 0 || elapsed < 1.0) continue;
    const double f = double(done_.load()) / double(total);
    const int width = 40, filled = int(f * width);
    std::fprintf(stderr, "\rrendering [%s%s] %3d%%", std::string(filled, '#').c_str(),
                 std::string(width - filled, ' ').c_str(), int(f * 100));
    std::fflush(stderr);
    shown_ = true;
  }
}

}  // namespace shadecast::cli
