// The render options of `shadecast render` that change how a scene is rendered, with
// the command line's names, checks and messages, for every front end: the command line
// (cli/options.cpp parses them with CLI11 and calls the parsers below) and callers that
// give them by name (the library's with_options, shadecast.h, and so the Python
// module's keyword arguments). A new RenderSettings field is exposed by one field here,
// one line in applied_to and one line in render_options.cpp's table.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "shadecast/scene/render_settings.h"

namespace shadecast {

// The bounds the command line checks, by name or not.
inline constexpr int max_supersample = 64;
inline constexpr int max_threads = 4096;

// What the options change in a scene's own render settings.
struct SettingsOverrides {
  std::optional<ShadingMode> shading;
  std::optional<SpecularModel> specular_model;
  std::optional<PolygonMode> polygons;
  std::optional<FlatPoint> flat_point;
  std::optional<int> width, height;  // one alone keeps the camera's aspect ratio
  std::optional<int> supersample;
  int threads = 0;
  // Given by name only: the command line keeps its own (RenderCommand::aovs, ::kernel).
  std::optional<AovSet> aovs;
  std::optional<KernelRequest> kernel;

  // The scene's settings with these applied (camera: also each frame of a sequence).
  RenderSettings applied_to(RenderSettings s) const;
  CameraDesc applied_to(CameraDesc c) const;
};

// The one integer parser of the options: decimal digits only (no sign but '-', no
// "0x10", "1e3" or "12abc", no wrap-around beyond 32 or 64 bits) and a range, both said
// with the option when violated ("--width 0: must be an integer in [1, 65536]").
long long parse_integer_option(const std::string& text, const std::string& option, long long lo, long long hi);

// A comma-separated list ("z,n,id"), empty items dropped.
std::vector<std::string> split_list(const std::string& list);

// "--shading phong" and the like; InputError naming `option` for an unknown name.
ShadingMode parse_shading_option(const std::string& name, const char* option);
SpecularModel parse_specular_option(const std::string& name);  // --specular
PolygonMode parse_polygons_option(const std::string& name);     // --polygons
FlatPoint parse_flat_point_option(const std::string& name);     // --flat-point
std::vector<ShadingMode> parse_shading_list(const std::string& list, const char* option);
// --aov's comma-separated list (z, n, p, id, face, ambient, diffuse, specular, terms, lights).
AovSet parse_aov_option(const std::string& list);

// validate --mode's list: shading modes and "fixed" (Mesa's fixed-function lighting);
// empty or "all": every mode and fixed.
struct ValidateModes {
  std::vector<ShadingMode> modes;
  bool fixed_function = true;
};
ValidateModes parse_validate_modes(const std::string& list);

// Sets the option `name` (the command line's long name without "--") from its text as
// the command line would; InputError with the command line's message otherwise.
void set_render_option(SettingsOverrides& o, const std::string& name, const std::string& value);
// The names set_render_option knows, in the command line's order.
std::vector<std::string> render_option_names();

}  // namespace shadecast
