// SPDX-License-Identifier: Apache-2.0
// How many threads a TBB arena is made with for a requested count (`--threads`,
// `threads=`): TBB runs at most global_control's max_allowed_parallelism threads at once
// (by default the CPUs this process may use), and an arena asked for more prints TBB's
// own "TBB Warning: The number of workers is currently limited to ..." to standard error
// and runs with that many anyway. So the request is clamped to that limit here, where
// every arena is made (trace/render.cpp, scene/obj_reader.cpp), for every front end: the
// library and Python included. Saying so is the front end's (the command line's
// capped_threads, cli/option_checks.h). The bits do not depend on the count.
#pragma once

namespace shadecast {

// TBB's limit on threads running at once in this process (at least 1).
int arena_thread_limit();

// The arena's max_concurrency for a request: tbb::task_arena::automatic for 0 (all),
// else min(requested, arena_thread_limit()).
int arena_threads(int requested);

}  // namespace shadecast
