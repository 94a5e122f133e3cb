// A progress bar on stderr for `render`, shown only when stderr is a terminal and only
// once the render has taken more than a second (short renders print nothing).
#pragma once

#include <atomic>
#include <cstddef>
#include <thread>

namespace shadecast::cli {

class Progress {
 public:
  explicit Progress(bool enabled);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Thread-safe: the renderer calls it from its workers after each tile.
  void update(size_t done, size_t total);
  // Stops the bar and clears its line.
  void finish();

 private:
  void run();
  bool enabled_;
  std::atomic<bool> stop_{false};
  std::atomic<size_t> done_{0}, total_{0};
  bool shown_ = false;
  std::thread thread_;
};

}  // namespace shadecast::cli
