// SPDX-License-Identifier: Apache-2.0
// shadecast's library: the stable face of the renderer for other programs (docs/api.md).
// Load a scene (a file, or JSON text), render it with RenderSettings (its own, or
// changed by the command line's render options by name) into a Framebuffer with its
// AOVs and layers, write it as the command line does (EXR, PNG, JPEG), and judge an
// image of it against the ray caster. Link it with CMake:
//   find_package(shadecast) / target_link_libraries(app PRIVATE shadecast::shadecast)
// Everything here is plain C++ (std and the plain structs it includes): a program that
// uses it needs none of the renderer's own dependencies' headers. Errors throw
// shadecast::InputError (bad input: its message names the file and the field or line,
// as the command line prints it) or std::runtime_error (a file that cannot be written,
// the image plugin libshadecast-images.so not found beside the library).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "shadecast/base/error.h"
#include "shadecast/io/image.h"
#include "shadecast/scene/render_settings.h"
#include "shadecast/trace/framebuffer.h"
#include "shadecast/validate/bounds.h"

#define SHADECAST_API __attribute__((visibility("default")))

namespace shadecast::api {

// The library's version, "MAJOR.MINOR.PATCH" (the command line's --version).
SHADECAST_API const char* version();

// A scene loaded, checked and prepared, with its BVH built on first render. It is
// const: copies share it, and it may be rendered from several threads at once.
class SHADECAST_API Scene {
 public:
  // The render settings the scene file asks for (camera, shading, ...): what render()
  // is given when nothing is changed.
  const RenderSettings& settings() const;
  const std::string& path() const;            // the file (or the name given to parse_scene)
  std::vector<std::string> light_names() const;  // the per-light layers' names, in order
  std::string describe() const;               // `shadecast info`: counts, feature set, kernel
  // One line: the path, the counts and the settings that shape the image
  // ("scenes/showcase.json: 4 objects (3 meshes, 1 sphere), 9142 triangles, 3 lights;
  // phong shading, phong specular, 800 x 500, supersample 2"): Python's repr(Scene).
  std::string summary() const;

  // The camera and the lights, as the scene format writes them (JSON text: the camera's
  // object, the lights' array; every number in its shortest exact form).
  std::string camera_json() const;
  std::string lights_json() const;
  // The scene with another camera or other lights, given as that JSON and checked with
  // the file's keys and messages (a camera as --cameras checks each of its cameras): a
  // new value that shares this one's prepared geometry and BVH, so nothing is read or
  // built again (a turntable loads once). This scene is not changed; positions stay
  // relative to the loaded camera's (docs/numerics.md), as a --cameras sequence's
  // frames stay relative to its first camera. Other lights copy the prepared meshes in
  // memory (their lights live beside them); another camera copies nothing.
  Scene with_camera(const std::string& camera_json) const;
  Scene with_lights(const std::string& lights_json) const;

  // The library's side (load_scene and parse_scene make one).
  struct Impl;
  explicit Scene(std::shared_ptr<const Impl> impl);
  const Impl& impl() const { return *impl_; }

 private:
  std::shared_ptr<const Impl> impl_;
};

// How a scene is read and prepared, as `shadecast render`'s options for it say.
struct LoadOptions {
  // Scene keys set before the scene is read, as --set KEY=VALUE: ("camera.fov_y", "30"),
  // ("lights[0].color", "[1,0,0]"); the value JSON text or a bare word.
  std::vector<std::pair<std::string, std::string>> sets;
  std::string normals;           // as --normals (faces, all, or degrees); "": the scene's
  std::string missing_textures;  // as --missing-textures; "": its default (error)
};
// A scene file (docs/scene-format.md); mesh paths are resolved against its folder.
SHADECAST_API Scene load_scene(const std::string& path, const LoadOptions& options = {});
// A scene given as JSON text; `path` names it in messages and its folder resolves mesh
// paths ("" or a bare name: the current folder).
SHADECAST_API Scene parse_scene(const std::string& json, const std::string& path = "scene.json",
                                const LoadOptions& options = {});

// One option of render() or of load_scene, as `shadecast render --help` shows it: its
// long name without "--", its help, its value's form and its default ("" none shown).
struct OptionInfo {
  std::string name, help, value_form, default_text;
  bool load = false;  // an option of load_scene (LoadOptions), not of with_options
};
// The render options (with_options's, in the command line's order), then LoadOptions'.
SHADECAST_API std::vector<OptionInfo> option_table();

// Linear values as the 8-bit sRGB codes a PNG or JPEG preview holds (times 2^exposure,
// as `--exposure EV`; clamped to [0, 1], IEC 61966-2-1, rounded to nearest): `count`
// floats from `linear` to `codes`. InputError for an exposure outside [-64, 64] stops.
SHADECAST_API void to_srgb8(const float* linear, size_t count, uint8_t* codes, double exposure = 0);
// InputError unless `stops` is an exposure to_srgb8 and write_image take: finite, in [-64, 64].
SHADECAST_API void check_exposure(double stops);

// `settings` changed by the command line's render options, by their long names without
// "--" and as text: {"shading", "gouraud"}, {"width", "320"}, {"aov", "z,n,lights"},
// {"specular", "blinn"}, {"supersample", "4"}, {"threads", "2"}, {"kernel", "generic"}.
// Checked as the command line checks them (width alone keeps the aspect ratio, ...);
// InputError with the command line's message otherwise.
SHADECAST_API RenderSettings with_options(RenderSettings settings,
                                          const std::vector<std::pair<std::string, std::string>>& options);
// The names with_options knows.
SHADECAST_API std::vector<std::string> option_names();

// What a render did, as `render --stats` says it.
struct RenderStats {
  std::string kernel;         // the kernel that shaded the frame
  std::string features;       // the feature set and kernel, as lines of "key   value"
  std::string features_json;  // the feature set as a JSON object (`render --stats-json`'s "features")
  std::string isa;            // "embree avx512, kernels avx512 (native)": no pixel depends on it
  double prepass_s = 0, trace_shade_s = 0;
  size_t nonfinite_pixels = 0;  // values computed as NaN or infinity, stored as 0
};

// Renders the scene as `settings` say: the same pixels, bit for bit, as `shadecast
// render` with the same settings, for any thread count. After watch_signals(), a
// SIGINT, SIGTERM or SIGHUP stops it between tiles (std::runtime_error "interrupted");
// a frame larger than the memory the process may allocate is an InputError naming its
// size, not a bare std::bad_alloc.
SHADECAST_API Framebuffer render(const Scene& scene, const RenderSettings& settings, RenderStats* stats = nullptr);

// Installs the library's handler for SIGINT, SIGTERM and SIGHUP, for a host that goes on
// after them (Python): it removes the temporary files of writes in progress, makes a
// render stop between tiles and a write fail, and hands the signal on to the handler it
// replaced. A signal the process ignores stays ignored. Once per process.
SHADECAST_API void watch_signals();

// For a host whose own signal handlers run on its thread after the signal (Python's,
// by PyErr_CheckSignals; SIGALRM's, say, which watch_signals does not catch):
// start_interruptible_work before a render and its writes (it returns a token), then
// interrupt_unless_committed(check, token) now and then from the host's thread: when
// `check` returns true (a handler raised) and no output was written since the token,
// every render stops between tiles and every write before its rename, until the next
// start. Writes wait while `check` runs, so work it stops has replaced no output.
// Returns whether it stopped them.
SHADECAST_API unsigned start_interruptible_work();
SHADECAST_API bool interrupt_unless_committed(const std::function<bool()>& check, unsigned since);

// Refuses, before any work, outputs (path, the argument that names it) that are one of
// the scene's input files (scene, OBJ, MTL) or one another, after following links, or
// cannot be written (the command line's check: docs/numerics.md). InputError.
SHADECAST_API void check_outputs(const Scene& scene, const std::vector<std::pair<std::string, std::string>>& outputs);
inline Framebuffer render(const Scene& scene, RenderStats* stats = nullptr) {
  return render(scene, scene.settings(), stats);
}

// The frame as a plain image (io/image.h): R G B A and its AOV channels and layers as
// `shadecast render` names them (docs/output.md), the framebuffer's bits unchanged.
// `compression`: none, rle, zips, zip or piz, for when it is written as an EXR.
SHADECAST_API Image to_image(const Framebuffer& fb, const std::string& compression = default_exr_compression);
// The same with the provenance `shadecast render` records in its EXR header (docs/output.md:
// the inputs' hashes, the settings, how the scene was read), for the frame that
// render(scene, settings) made.
SHADECAST_API Image to_image(const Framebuffer& fb, const Scene& scene, const RenderSettings& settings,
                             const std::string& compression = default_exr_compression);
// Writes an image as `shadecast render -o path` does: `.exr` with its channels,
// attributes and compression, `.png`/`.jpg` an 8-bit sRGB preview of its R, G, B;
// written whole or not at all. EXR and PNG are written by the library itself; the first
// JPEG loads the image plugin (OpenImageIO), as validate_image of a PNG, JPEG or TIFF does.
// `exposure`: the stops a PNG or JPEG is exposed at (`--exposure EV`; an EXR is unscaled).
SHADECAST_API void write_image(const std::string& path, const Image& image, double exposure = 0);
// write_image(path, to_image(fb, compression)).
SHADECAST_API void write_image(const std::string& path, const Framebuffer& fb, const std::string& compression = default_exr_compression);

// `shadecast validate SCENE --image FILE`: an image of the scene (another renderer's,
// or a framebuffer) judged against the ray caster's render in `settings.shading`
// (docs/validation.md, "Validating your own renderer").
struct Validation {
  bool held = false;   // every judged pixel within its bound (exit 0; exceeded: exit 3)
  std::string text;    // the report as the command line prints it
  std::string json;    // the whole report as `--json` writes it
};
SHADECAST_API Validation validate_image(const Scene& scene, const RenderSettings& settings, const std::string& image_path,
                                        double max_error = default_max_error);
// The same for pixels in memory (their RGBA; the framebuffer's AOVs are not read).
SHADECAST_API Validation validate_image(const Scene& scene, const RenderSettings& settings, const Framebuffer& image,
                                        double max_error = default_max_error);

// `shadecast validate SCENE --mode ...`: the ray caster against a real rasterizer
// (OpenGL 4.5 over EGL: headless Mesa, or a GPU's driver), pixel by pixel, per mode
// (docs/validation.md). `modes`: none, flat, gouraud, phong and fixed (Mesa's fixed
// function), as --mode names them; empty: all. `json` holds one report per mode.
// Throws std::runtime_error where the build has no OpenGL or no EGL display opens.
SHADECAST_API Validation validate_raster(const Scene& scene, const RenderSettings& settings,
                                         const std::vector<std::string>& modes = {}, double max_error = default_max_error);

}  // namespace shadecast::api
