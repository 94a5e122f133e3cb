// SPDX-License-Identifier: Apache-2.0
#include "job/frame_memory.h"

#include <fmt/format.h>

#include "base/memory_stats.h"
#include "shadecast/base/error.h"
#include "shadecast/trace/framebuffer.h"

namespace shadecast {

size_t framebuffer_bytes(const RenderSettings& s, size_t lights) {
  const Crop c = s.crop.value_or(Crop{0, 0, s.camera.width, s.camera.height});
  return Framebuffer::bytes_for(c.x1 - c.x0, c.y1 - c.y0, s.aovs, lights);
}

size_t frame_memory_bytes(const RenderSettings& s, size_t lights, bool preview) {
  const Crop c = s.crop.value_or(Crop{0, 0, s.camera.width, s.camera.height});
  const size_t preview_bytes = size_t(c.x1 - c.x0) * size_t(c.y1 - c.y0) * 3;
  return 2 * framebuffer_bytes(s, lights) + (preview ? preview_bytes : 0);
}

void check_frame_memory(const RenderSettings& s, size_t lights, bool preview, const std::string& where,
                        size_t map_bytes) {
  const size_t need = frame_memory_bytes(s, lights, preview);
  const size_t have = available_memory_bytes();
  constexpr double gib = double(1ull << 30);
  const std::string maps =
      map_bytes ? fmt::format(" beside the {:.2f} GiB its texture maps hold", double(map_bytes) / gib) : "";
  if (need > have)
    throw InputError(fmt::format(
        "{}: a {} x {} frame needs about {:.2f} GiB{}, more than the {:.2f} GiB this process can allocate now "
        "(the least of MemAvailable, the cgroup's memory.max and ulimit -v); render it in parts (--tile i/n, "
        "or the library's crop)",
        where, s.camera.width, s.camera.height, double(need) / gib, maps, double(have) / gib));
}

}  // namespace shadecast
