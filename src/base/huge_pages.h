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
