// SPDX-License-Identifier: Apache-2.0
#include "base/huge_pages.h"

#include <cstdint>
#include <new>

#include <sys/mman.h>

namespace shadecast {

void* map_huge_pages(size_t bytes) {
  // Over-map by 2 MiB and trim, so the mapping starts on a huge-page boundary (the kernel
  // gives a huge page only to a whole aligned 2 MiB inside one mapping).
  void* raw = ::mmap(nullptr, bytes + huge_page_bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE,
                     -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  const uintptr_t start = uintptr_t(raw), a = (start + huge_page_bytes - 1) & ~uintptr_t(huge_page_bytes - 1);
  if (a > start) ::munmap(raw, a - start);
  if (const uintptr_t tail = start + bytes + huge_page_bytes - (a + bytes)) ::munmap(reinterpret_cast<void*>(a + bytes), tail);
  void* p = reinterpret_cast<void*>(a);
  ::madvise(p, bytes, MADV_HUGEPAGE);
  return p;
}

}  // namespace shadecast
