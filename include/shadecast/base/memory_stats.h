// The process's peak resident memory so far (VmHWM in /proc/self/status), for the
// per-stage figures of `--stats` and the benchmarks. Linux only; 0 where unknown.
#pragma once

#include <cstddef>

namespace shadecast {

size_t peak_resident_bytes();

}  // namespace shadecast
