// libFuzzer target: any bytes as an OBJ (with a fixed small MTL) must load or be
// refused with InputError; never crash, hang, or trip a sanitizer. Run by
// scripts/fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <string>

#include "shadecast/base/error.h"
#include "shadecast/scene/mesh_loader.h"
#include "shadecast/scene/normals.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    shadecast::Mesh mesh = shadecast::parse_obj(text, "newmtl a\nKd 0.5 0.5 0.5\nNs 10\n", "fuzz.obj");
    shadecast::prepare_mesh(mesh);
  } catch (const shadecast::InputError&) {
  }
  return 0;
}
