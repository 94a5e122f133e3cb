#include "shadecast/base/memory_stats.h"

#include <cstdio>
#include <cstring>

namespace shadecast {

size_t peak_resident_bytes() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return 0;
  char line[256];
  size_t kib = 0;
  while (std::fgets(line, sizeof line, f))
    if (std::strncmp(line, "VmHWM:", 6) == 0) {
      if (std::sscanf(line + 6, "%zu", &kib) != 1) kib = 0;
      break;
    }
  std::fclose(f);
  return kib * 1024;
}

}  // namespace shadecast
