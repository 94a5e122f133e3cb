// SPDX-License-Identifier: Apache-2.0
// Recycled huge pages (base/huge_pages.h): a released array's pages back a later
// framebuffer, within the budget, and the framebuffer's values are a fresh one's.
#include <catch2/catch.hpp>

#include <cstring>

#include "base/huge_pages.h"
#include "scene/thp_buffer.h"
#include "shadecast/trace/framebuffer.h"

using namespace shadecast;

namespace {

// A released parse array of `mib` MiB, every word 0xffffffff (a NaN as a float): what
// recycled pages hold when a framebuffer takes them.
void release_filled(size_t mib) {
  obj::ThpBuffer<uint32_t> b;
  b.resize_for_overwrite((mib << 20) / 4);
  std::memset(b.data(), 0xff, mib << 20);
  b.release();
}

// The framebuffer's arrays, word for word, against the values a fresh one holds.
size_t words_not(const void* p, size_t words, uint32_t expected) {
  size_t wrong = 0;
  for (size_t i = 0; i < words; ++i) {
    uint32_t w;
    std::memcpy(&w, static_cast<const char*>(p) + 4 * i, 4);
    wrong += w != expected;
  }
  return wrong;
}

}  // namespace

TEST_CASE("released huge pages are kept within the budget and back a framebuffer with its own values",
          "[huge_pages][image]") {
  REQUIRE(recycled_pages_kept() == 0);
  release_filled(6);  // budget 0 (the default): unmapped
  CHECK(recycled_pages_kept() == 0);

  set_recycled_pages_budget(size_t(10) << 20);
  release_filled(6);
  CHECK(recycled_pages_kept() == size_t(6) << 20);
  release_filled(6);  // 4 MiB of it fit the budget, the rest is unmapped
  CHECK(recycled_pages_kept() == size_t(10) << 20);

  // 1024 x 768: layers 3 x 9 MiB (made first: they take every kept page), RGBA 12 MiB, Z 3 MiB.
  AovSet aovs;
  aovs.z = aovs.ambient = aovs.diffuse = aovs.specular = true;
  const Framebuffer fb(1024, 768, aovs);
  const size_t n = fb.pixels();
  CHECK(recycled_pages_kept() == 0);
  CHECK(words_not(fb.rgba.data(), 4 * n, 0) == 0);
  CHECK(words_not(fb.layers.data(), 9 * n, 0) == 0);
  uint32_t miss;
  std::memcpy(&miss, &Framebuffer::miss_depth, 4);
  CHECK(words_not(fb.z.data(), n, miss) == 0);

  // A lower budget gives back what it no longer covers; budget 0 keeps nothing.
  release_filled(8);
  CHECK(recycled_pages_kept() == size_t(8) << 20);
  set_recycled_pages_budget(size_t(3) << 20);  // (whole huge pages: 2 MiB)
  CHECK(recycled_pages_kept() == size_t(2) << 20);
  set_recycled_pages_budget(0);
  CHECK(recycled_pages_kept() == 0);
  release_filled(2);
  CHECK(recycled_pages_kept() == 0);
}
