// SPDX-License-Identifier: Apache-2.0
#include "base/arena_threads.h"

#include <algorithm>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

namespace shadecast {

int arena_thread_limit() {
  const size_t limit = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  return int(std::clamp<size_t>(limit, 1, 1 << 20));
}

int arena_threads(int requested) {
  return requested > 0 ? std::min(requested, arena_thread_limit()) : int(tbb::task_arena::automatic);
}

}  // namespace shadecast
