// SPDX-License-Identifier: Apache-2.0
// A render job: the scene (prepared once), the settings the front end changes, the
// camera sequence, the frames to make and where each goes, loaded and checked before
// any frame is rendered. Both front ends make one: `shadecast render` (cli/) from its
// arguments, the library's render (api/, and Python over it) one frame at a time; the
// job is where the frames are planned, their inputs listed and hashed, their memory and
// outputs checked and their provenance made, so no front end keeps its own copy.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "io/provenance.h"
#include "options/render_options.h"
#include "scene/material.h"
#include "scene/normals_rule.h"
#include "scene/scene.h"
#include "scene/scene_overrides.h"

namespace shadecast {

// --frames A:B:S of a camera sequence: frames A, A + S, ... up to B (inclusive).
struct FrameSpan {
  int first = 0, last = 0, step = 1;
};

// What a front end asks to render.
struct RenderRequest {
  std::string scene;    // a scene file, "-" (standard input) or a bare OBJ (job/scene_source.h)
  std::vector<SceneOverride> scene_sets;  // --set KEY=VALUE, applied before the scene is read
  std::string cameras;  // a camera sequence (one frame per camera), or empty: the scene's camera
  std::optional<int> frame;         // --frame N of the sequence
  std::optional<FrameSpan> frames;  // --frames A:B:S (neither: every camera)
  SettingsOverrides overrides;      // on the scene's settings and each camera
  std::optional<std::pair<int, int>> tile;  // band i of n of every frame
  std::optional<NormalsRule> normals;       // replaces the scene's `normals` rule
  MissingTextures missing_textures = MissingTextures::error;
  // Where each frame goes: a '#' run is replaced by the frame number of a sequence
  // (frame_path). `preview` may be empty; `stats_json` is "", "-" (stdout) or a file.
  std::string output, preview, stats_json;
  // Called with each loader warning as soon as the scene is prepared (null: quiet).
  std::function<void(const std::string&)> warn;
};

// One frame (or band) to make: its settings, where it goes and what messages call it.
struct FrameJob {
  int frame = 0;
  RenderSettings settings;
  std::string output, preview;
  std::string where;  // the scene, and the frame of its sequence
};

// A loaded job: the scene (with its camera sequence's first camera, whose position is
// the origin every frame is traced relative to, so one BVH serves them all), the planned
// frames and what the inputs hash to.
struct RenderJob {
  Scene scene;
  std::vector<FrameJob> frames;
  PendingHashes hashes;  // made while the frames render; provenance() waits for them
  std::string preparation;  // how the scene was prepared (Provenance::preparation)
  bool sequence = false;
  std::optional<std::pair<int, int>> tile;

  // What frame `f` records of how it was made (io/provenance.h), with the BVH's build.
  ImageMetadata provenance(const FrameJob& f, bool fast_bvh) const;
};

// Loads the scene (preparing what the frames' settings need: needs(), shade/features.h)
// and the camera sequence, plans every frame, starts hashing the inputs (the first
// provenance() waits for them, and says a file that could not be read), and checks,
// before any frame is rendered, every frame's outputs against every input and each
// other (once) and every frame's memory. The load's released arrays are kept for the
// first frame's framebuffer (set_recycled_pages_budget, base/huge_pages.h): the front
// end sets the budget back to 0 once that frame is made. Throws InputError naming the
// file, option or frame.
RenderJob load_render_job(const RenderRequest& request);

// How the scene is prepared, as far as it changes pixels ("normals=... missing_textures=...
// set:KEY=VALUE ...": Provenance::preparation), for every front end that records it.
std::string preparation_text(const SceneDesc& d, const std::vector<SceneOverride>& sets);

// "out/frame_####.exr" with frame 7: the run of '#' replaced by the zero-padded number.
std::string frame_path(const std::string& pattern, int frame);

}  // namespace shadecast
