// SPDX-License-Identifier: Apache-2.0
#include "base/huge_pages.h"

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <mutex>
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

namespace {

struct Kept {
  char* p;
  size_t bytes;
};
std::mutex kept_mutex;
Kept kept[16];  // under kept_mutex: the first kept_count are mappings kept whole
size_t kept_count = 0, kept_bytes = 0, budget = 0;

bool huge_aligned(const void* p, size_t bytes) {
  return uintptr_t(p) % huge_page_bytes == 0 && bytes % huge_page_bytes == 0;
}

}  // namespace

void set_recycled_pages_budget(size_t bytes) {
  const std::lock_guard lock(kept_mutex);
  budget = bytes / huge_page_bytes * huge_page_bytes;
  while (kept_bytes > budget) {  // a lower budget gives back what it no longer covers, last kept first
    Kept& k = kept[kept_count - 1];
    const size_t n = std::min(k.bytes, kept_bytes - budget);
    ::munmap(k.p + k.bytes - n, n);
    k.bytes -= n;
    kept_bytes -= n;
    if (k.bytes == 0) --kept_count;
  }
}

void release_huge_pages(void* p, size_t bytes) {
  if (!p) return;
  char* const c = static_cast<char*>(p);
  size_t keep = 0;
  if (huge_aligned(p, bytes)) {
    const std::lock_guard lock(kept_mutex);
    if (kept_count < std::size(kept) && kept_bytes < budget) {
      keep = std::min(bytes, budget - kept_bytes);  // (a whole number of huge pages: both are)
      kept[kept_count++] = {c, keep};
      kept_bytes += keep;
    }
  }
  if (keep < bytes) ::munmap(c + keep, bytes - keep);
}

size_t recycle_huge_pages(void* dest, size_t bytes) {
  if (!huge_aligned(dest, bytes)) return 0;
  char* const d = static_cast<char*>(dest);
  const std::lock_guard lock(kept_mutex);
  size_t moved = 0;
  while (moved < bytes && kept_count > 0) {
    Kept& k = kept[kept_count - 1];
    const size_t n = std::min(k.bytes, bytes - moved);
    if (::mremap(k.p, n, n, MREMAP_MAYMOVE | MREMAP_FIXED, d + moved) == MAP_FAILED) break;
    ::madvise(d + moved, n, MADV_HUGEPAGE);
    moved += n;
    kept_bytes -= n;
    k.p += n;
    k.bytes -= n;
    if (k.bytes == 0) --kept_count;
  }
  return moved;
}

size_t recycled_pages_kept() {
  const std::lock_guard lock(kept_mutex);
  return kept_bytes;
}

}  // namespace shadecast
