// SPDX-License-Identifier: Apache-2.0
// The one memory estimate of a frame, and the one refusal of a frame that cannot fit,
// for every front end (the command line before its first frame, the library before
// each render).
#pragma once

#include <cstddef>
#include <string>

#include "shadecast/scene/render_settings.h"

namespace shadecast {

// What one frame holds at once: its framebuffer, and while it is written its image
// (frame_image: as many bytes as the framebuffer's values; the encoding streams to the
// file) and, with `preview`, an 8-bit preview. Supersampling adds nothing: samples are
// box-filtered per 4x4 packet, never stored.
size_t frame_memory_bytes(const RenderSettings& s, size_t lights, bool preview);
// Its framebuffer alone (Framebuffer::bytes_for of the crop, or the whole frame).
size_t framebuffer_bytes(const RenderSettings& s, size_t lights);

// Refuses, before anything is allocated, a frame that cannot fit in what the process
// may still allocate (a bad_alloc after seconds of rendering otherwise, or the OOM
// killer). `where` starts the message (the scene, and the frame of a sequence).
// `map_bytes` is what the scene's texture maps already hold (TextureSampler::
// memory_bytes): said in the message beside the frame's need, not compared again,
// since it is already gone from what the process may allocate.
void check_frame_memory(const RenderSettings& s, size_t lights, bool preview, const std::string& where,
                        size_t map_bytes = 0);

}  // namespace shadecast
