// SPDX-License-Identifier: Apache-2.0
// A growable array in transparent huge pages (ThpBuffer) and a chunk's run inside one
// (Span): the OBJ reader's per-thread parse arrays and its dedup tables.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

#include <sys/mman.h>

#include <tbb/parallel_for.h>

#include "base/huge_pages.h"

namespace shadecast::obj {

// A growable array in its own anonymous mapping, advised for transparent huge pages.
// The parse's arrays are written once, front to back: on this project's virtual machines
// a first touch of a 4 KiB page costs about 10 us, so a million-triangle file's 30,000
// page faults were most of its load; in 2 MiB pages they are a few dozen. Grows by
// mremap (no copy). Only what is written becomes resident (in 2 MiB steps).
template <class T>
class ThpBuffer {
 public:
  ThpBuffer() = default;
  ThpBuffer(const ThpBuffer&) = delete;
  ThpBuffer& operator=(const ThpBuffer&) = delete;
  ~ThpBuffer() { release(); }

  size_t size() const { return size_; }
  T* data() { return data_; }
  const T* data() const { return data_; }
  T& operator[](size_t i) { return data_[i]; }
  const T& operator[](size_t i) const { return data_[i]; }
  void push_back(const T& x) {
    if (size_ == capacity_) grow(size_ + 1);
    data_[size_++] = x;
  }
  void reserve(size_t n) {
    if (n > capacity_) grow(n);
  }
  // Whether to use 2 MiB pages (before the first element; a small file's load does not:
  // each touched huge page is 2 MiB resident).
  void use_huge_pages(bool on) { huge_ = on; }
  // Size n; the new elements are whatever the mapping holds (zero where never written).
  void resize_for_overwrite(size_t n) {
    if (n > capacity_) grow(n);
    size_ = n;
  }
  void release() {
    if (data_ && huge_) release_huge_pages(data_, bytes_);  // kept for a later array (base/huge_pages.h)
    else if (data_) ::munmap(data_, bytes_);
    data_ = nullptr;
    size_ = capacity_ = bytes_ = 0;
  }

 private:
  static constexpr size_t huge = huge_page_bytes, small = size_t(64) << 10;
  void grow(size_t need) {
    // Huge pages: at least 2 MiB, 2 MiB-aligned, in 2 MiB steps. Otherwise (a small
    // file, use_huge_pages(false)) 64 KiB steps and 4 KiB pages.
    const size_t step = huge_ ? huge : small;
    const size_t want = std::max({need * sizeof(T), 2 * bytes_, step});
    const size_t bytes = (want + step - 1) / step * step;
    void* p;
    if (!data_ && huge_) {
      p = map_huge_pages(bytes);  // 2 MiB-aligned (base/huge_pages.h)
    } else if (!data_) {
      p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
      if (p == MAP_FAILED) throw std::bad_alloc();
    } else {
      p = ::mremap(data_, bytes_, bytes, MREMAP_MAYMOVE);
      if (p == MAP_FAILED) throw std::bad_alloc();
    }
    if (huge_) ::madvise(p, bytes, MADV_HUGEPAGE);
    data_ = static_cast<T*>(p);
    bytes_ = bytes;
    capacity_ = bytes / sizeof(T);
  }

  bool huge_ = true;
  T* data_ = nullptr;
  size_t size_ = 0, capacity_ = 0, bytes_ = 0;
};

// A chunk's run of elements in its thread's buffer (a thread parses a chunk from start
// to end, so the run is contiguous). Pointers into it are stable once parsing is done.
template <class T>
struct Span {
  ThpBuffer<T>* buffer = nullptr;
  size_t first = 0, count = 0;
  void open(ThpBuffer<T>& b) {
    buffer = &b;
    first = b.size();
    count = 0;
  }
  void push_back(const T& x) {
    buffer->push_back(x);
    ++count;
  }
  size_t size() const { return count; }
  bool empty() const { return count == 0; }
  T& operator[](size_t i) { return (*buffer)[first + i]; }
  const T& operator[](size_t i) const { return (*buffer)[first + i]; }
  const T* begin() const { return count ? buffer->data() + first : nullptr; }
  const T* end() const { return count ? buffer->data() + first + count : nullptr; }
};

// The whole `unit`-aligned pages inside [p, p + bytes) (a power of two): [lo, hi), empty
// where hi <= lo.
struct WholePages {
  uintptr_t lo, hi;
  WholePages(const void* p, size_t bytes, uintptr_t unit)
      : lo((uintptr_t(p) + unit - 1) & ~(unit - 1)), hi((uintptr_t(p) + bytes) & ~(unit - 1)) {}
  bool empty() const { return hi <= lo; }
  void* start() const { return reinterpret_cast<void*>(lo); }
  size_t bytes() const { return hi - lo; }
};

// Advises the whole 2 MiB pages inside an array the reader is about to fill (the Mesh's
// own vectors, from the heap) for transparent huge pages.
inline void advise_huge(const void* p, size_t bytes) {
  const WholePages w(p, bytes, huge_page_bytes);
  if (!w.empty()) ::madvise(w.start(), w.bytes(), MADV_HUGEPAGE);
}

// Faults the whole pages of [p, p + bytes) in for writing (MADV_POPULATE_WRITE, Linux
// 5.14; on an older kernel the call fails and the first write faults them as before).
inline void populate(const void* p, size_t bytes) {
  const WholePages w(p, bytes, 4096);
  if (!w.empty()) ::madvise(w.start(), w.bytes(), MADV_POPULATE_WRITE);
}

// An array (the Mesh's, the framebuffer's) resized to n, its memory advised for huge pages and faulted in, a 2 MiB
// slice a task on the threads of the caller's arena, before std::vector's serial
// value-initialisation touches it: the kernel's page clearing, most of a fresh array's
// first touch on this project's machines (a 4 KiB fault about 10 us, above), then runs
// on every core (bench/RESULTS.md, "Issue 34 item 2").
template <class Vector>
void resize_faulted_in(Vector& v, size_t n) {
  v.reserve(n);
  const size_t bytes = n * sizeof(v[0]);
  advise_huge(v.data(), bytes);
  constexpr size_t slice = size_t(2) << 20;
  char* const base = reinterpret_cast<char*>(v.data());
  tbb::parallel_for(size_t(0), (bytes + slice - 1) / slice,
                    [&](size_t s) { populate(base + s * slice, std::min(slice, bytes - s * slice)); });
  v.resize(n);
}

// The same for an empty std::vector that takes its whole 2 MiB pages from the pages
// released by earlier arrays (base/huge_pages.h, recycle_huge_pages) before any fresh
// one: moved under it, not faulted in. They are not zero: resize value-initialises
// every element, so the array's values are what a fresh one's would be.
template <class T>
void resize_recycled(std::vector<T>& v, size_t n) {
  v.reserve(n);
  const WholePages w(v.data(), n * sizeof(T), huge_page_bytes);
  if (v.empty() && !w.empty()) recycle_huge_pages(w.start(), w.bytes());
  resize_faulted_in(v, n);
}

}  // namespace shadecast::obj
