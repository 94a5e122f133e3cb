// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: any bytes as a texture map must be read or refused (one failure
// message), never crash, hang, or trip a sanitizer; and no silent acceptance: a map that
// is read has a pyramid whose every lookup, under every filter, is finite and inside
// [0, max_texel] (docs/numerics.md, "Maps"), max_texel itself at most 1e30. Run by
// scripts/fuzz.sh.
// The first byte picks the file's extension (OpenImageIO picks its reader by it, then by
// content), the rest is the file. Headers claiming more than 1 M values are skipped:
// under ASan a big but admissible allocation is libFuzzer's "out of memory", not a
// finding (the budget's refusal of larger ones is tests/test_hostile_input.cpp's).
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include <OpenImageIO/imageio.h>

#include "base/exr_header_check.h"
#include "base/muted_stderr.h"
#include "scene/scene.h"
#include "scene/texture_plugin.h"

namespace {

const char* const extensions[] = {"png", "jpg", "tif", "exr", "hdr", "bmp", "tga", "pnm", "gif", "webp"};

std::string write_input(const uint8_t* data, size_t size) {
  const std::string path = "/tmp/shadecast-fuzz-" + std::to_string(getpid()) + "." +
                           extensions[data[0] % (sizeof(extensions) / sizeof(extensions[0]))];
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) __builtin_trap();
  if (size > 1 && std::fwrite(data + 1, 1, size - 1, f) != size - 1) __builtin_trap();
  std::fclose(f);
  return path;
}

bool small_enough(const std::string& path) {
  // One thread for OpenImageIO's decoders (the fuzzer runs one input at a time), and no
  // "libpng error:" lines on the fuzzer's log (the map reader mutes its own).
  static const bool once = OIIO::attribute("debug", 0) && OIIO::attribute("threads", 1) && OIIO::attribute("exr_threads", 1);
  (void)once;
  // An EXR header larger than the file is the map reader's refusal, before OpenImageIO
  // would allocate what it declares (base/exr_header_check.h).
  if (!shadecast::exr_header_refusal(path).empty()) return true;
  const shadecast::MutedStderr muted;
  auto in = OIIO::ImageInput::open(path);
  if (!in) return true;  // refused by the reader too
  const OIIO::ImageSpec& s = in->spec();
  return double(s.width) * double(s.height) * double(s.depth) * double(s.nchannels) <= 1e6;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace sc = shadecast;
  if (size == 0) return 0;
  const std::string path = write_input(data, size);
  if (small_enough(path)) {
    const sc::OpenedTextures opened = sc::open_oiio_textures({{path, "fuzz.mtl", 1, "map_Kd"}});
    if (!opened.sampler || opened.failures.size() > 1) __builtin_trap();
    if (opened.failures.empty()) {
      const float most = opened.sampler->max_texel(0);
      if (!(most >= 0 && double(most) <= sc::max_shading_value)) __builtin_trap();
      for (int i = 0; i < 64; ++i) {
        const float s = float(i % 8) / 7.0f * 1.5f - 0.25f, t = float(i / 8) / 7.0f * 1.5f - 0.25f;
        const float d = std::ldexp(1.0f, -(i % 12));
        for (sc::TextureFilter filter : sc::texture_filters)
          for (bool clamp : {false, true}) {
            const sc::Rgb v = opened.sampler->sample(0, s, t, clamp, {d, 0, 0, d}, filter);
            for (float c : {v.r, v.g, v.b})
              if (!(c >= 0 && c <= most * (1 + 1e-6f))) __builtin_trap();  // also a NaN; a lerp rounds
          }
      }
    }
  }
  std::remove(path.c_str());
  return 0;
}
