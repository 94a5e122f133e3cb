// SPDX-License-Identifier: Apache-2.0
// Anonymous mappings that start on a 2 MiB boundary and are advised for transparent huge
// pages: the large buffers that are filled once (the OBJ reader's arrays, scene/
// thp_buffer.h; a CheckedFile's gather buffer, base/atomic_file.h). On this project's
// virtual machines a 4 KiB page's first touch costs about 9 us whether the page is new
// to the guest or not (a fault is the hypervisor's work), while a 2 MiB page costs one
// fault and the clearing: 0.1 to 0.4 ms a MiB where the host already backs it, up to
// 2 ms where it does not (bench/RESULTS.md, "Issue 34 items 5/6: fresh memory").
#pragma once

#include <cstddef>

namespace shadecast {

inline constexpr size_t huge_page_bytes = size_t(2) << 20;

// `bytes` (a multiple of huge_page_bytes) of zero pages, 2 MiB-aligned, MAP_NORESERVE,
// advised for huge pages; nothing is resident until written. Throws std::bad_alloc.
void* map_huge_pages(size_t bytes);

}  // namespace shadecast

namespace shadecast {

// Recycling (a process-wide pool of released huge-page mappings): a mapping released
// here is kept, up to the budget, instead of unmapped, and moved (mremap: no copy, no
// fault) under the next large array that asks for it. Pages kept are resident and not
// zero. The budget is 0 (nothing kept) until a program sets it; a lower one unmaps what
// is kept beyond it. A program that sets it to the first frame's framebuffer bytes
// (Framebuffer::bytes_for) before the load keeps the load's released arrays for that
// framebuffer and no more: what is kept during the BVH build is what the framebuffer
// would have added after it, so the peak (VmHWM) does not grow.
void set_recycled_pages_budget(size_t bytes);
// Gives back a mapping from map_huge_pages (or one grown from it by mremap): kept while
// the budget allows, otherwise unmapped.
void release_huge_pages(void* p, size_t bytes);
// Moves kept pages onto [dest, dest + bytes) (both 2 MiB-aligned) from its start and
// returns how many bytes were moved (a multiple of huge_page_bytes, maybe 0). What was
// mapped there before is replaced; the moved pages hold whatever their last user left.
size_t recycle_huge_pages(void* dest, size_t bytes);
// The bytes kept now (tests).
size_t recycled_pages_kept();

}  // namespace shadecast
