// libFuzzer target: any bytes as a scene file must parse or be refused with
// InputError; never crash, hang, or trip a sanitizer. Run by scripts/fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <string>

#include "shadecast/base/error.h"
#include "shadecast/scene/scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)shadecast::parse_scene(text, "fuzz.json");
  } catch (const shadecast::InputError&) {
  }
  return 0;
}
