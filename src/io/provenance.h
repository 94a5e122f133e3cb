// SPDX-License-Identifier: Apache-2.0
// What made an image, written into every EXR header as named string attributes
// ("shadecast:..."; `iinfo -v` and `exrheader` list them), so that a farm's parts can be
// checked before they are used: `render --skip-existing` keeps a finished frame or band
// only when it was made exactly as it would be made now, and `shadecast assemble`
// refuses a band made from other inputs (docs/output.md, "Provenance").
//   shadecast:version           the shadecast version
//   shadecast:scene_sha256      SHA-256 of the scene file's content
//   shadecast:meshes_sha256     of each OBJ file, in the scene's object order (space-separated;
//                               left out when there is none)
//   shadecast:materials_sha256  of each MTL file those OBJ files read, in the order read (idem)
//   shadecast:cameras_sha256    of the camera sequence (--cameras only)
//   shadecast:maps_sha256       of each texture map, in Scene::textures' order (left out when
//                               there is none)
//   shadecast:maps_missing      the maps not found under --missing-textures warn, each as its
//                               MTL names it (relative to the MTL's folder), in the order
//                               named: a frame made without a map is made again once it is
//                               there, even where another map's hashes alone would agree
//   shadecast:settings          every render setting that can change a pixel (settings_text),
//                               then how the scene was prepared (normals, missing_textures)
//   shadecast:frame             the frame number (--cameras only)
//   shadecast:tile              i/n (--tile only)
//   shadecast:bvh               fast or quality: recorded, not compared (see below)
// Content, not paths: parts rendered where the scene is mounted elsewhere agree.
#pragma once

#include <future>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "shadecast/io/image.h"
#include "shadecast/scene/render_settings.h"
#include "scene/scene.h"

namespace shadecast {

struct InputHashes {
  std::string scene;
  std::vector<std::string> meshes, materials;
  std::vector<std::string> maps;
  std::vector<std::string> missing_maps;  // Scene::missing_textures, as their MTL names them
  std::string cameras;  // empty without a camera sequence
};

// What hash_inputs reads: the scene file (or its text, read from standard input), every
// mesh's OBJ and MTL files (Mesh::source, material_files), every texture map
// (Scene::textures), the maps not found, and the camera sequence, if any. Paths and text
// only, copied from the scene, so another thread can hash them while it is rendered.
struct InputFiles {
  std::string scene;
  std::optional<std::string> scene_text;
  std::vector<std::string> meshes, materials, maps;
  std::vector<std::string> missing_maps;  // as InputHashes::missing_maps (not hashed)
  std::string cameras;
};
InputFiles input_files(const Scene& scene, const std::string& cameras_path, const std::string* scene_text = nullptr);

// Hashes them. Throws InputError naming a file it cannot read.
InputHashes hash_inputs(const InputFiles& files);
// The same for a scene: hash_inputs(input_files(...)).
InputHashes hash_inputs(const Scene& scene, const std::string& cameras_path, const std::string* scene_text = nullptr);

// The inputs' hashes being made on a thread of their own (hash_inputs_later). SHA-256
// reads about 1 GB/s here, so a 1M-triangle OBJ's (86 MB) takes 70-90 ms, a fifth of
// the whole render; made while the BVH is built and the frame traced, it costs the
// process only what those leave of a core (issue 34 item 6, bench/RESULTS.md). get()
// waits for them and throws what hash_inputs threw.
class PendingHashes {
 public:
  PendingHashes() = default;
  explicit PendingHashes(std::shared_future<InputHashes> f) : future_(std::move(f)) {}
  const InputHashes& get() const { return future_.get(); }

 private:
  std::shared_future<InputHashes> future_;
};
// On another thread where `threads` (the frames' count, 0: all) lets the process use
// more than one; otherwise when first asked for, on the asking thread.
PendingHashes hash_inputs_later(InputFiles files, int threads);

// The settings that decide a pixel's bits, as one line of `key=value` pairs: the
// camera, shading, specular model, interpolation, two-sided rule, supersampling, AOVs,
// kernel and sample offset, numbers in their shortest exact form. Not the crop (the
// tile says it) nor the thread count (the bits do not depend on it).
std::string settings_text(const RenderSettings& s);

struct Provenance {
  std::string version;
  InputHashes inputs;
  RenderSettings settings;
  // The scene's preparation rules that change pixels, "normals=... missing_textures=..."
  // (appended to shadecast:settings; empty: none recorded).
  std::string preparation;
  std::optional<std::pair<int, int>> tile;  // i of n
  std::optional<int> frame;
  std::string bvh;  // "fast" or "quality"
};

ImageMetadata provenance_metadata(const Provenance& p);

// The attribute names compared by provenance_difference: all shadecast:... attributes
// but shadecast:bvh. Embree's two builds find the same nearest hit; they can differ
// only in which of two triangles at exactly the same distance along a ray is reported.
// So frames of one sequence rendered in batches of different sizes (and so, under
// `--bvh auto`, with different builds) are taken as made alike.
inline constexpr const char* provenance_attribute_prefix = "shadecast:";
inline constexpr const char* informative_attribute = "shadecast:bvh";

// Empty when `found` (a file's attributes) records the same provenance as `expected`,
// else the first thing that differs: the first item of a list that differs, e.g.
// `shadecast:settings: "shading=flat" (expected "shading=phong")`, or
// "has no shadecast:frame". Attributes named in `ignored` are not compared.
std::string provenance_difference(const ImageMetadata& expected, const ImageMetadata& found,
                                  const std::vector<std::string>& ignored = {});

// The value of attribute `name`, or null.
const std::string* find_attribute(const ImageMetadata& m, const std::string& name);

}  // namespace shadecast
