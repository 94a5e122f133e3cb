// Comparison sheets: the lecture's comparison slides for any scene, as one PNG.
// - modes: the scene rendered in each shading mode side by side;
// - terms: ambient | diffuse | specular | final for the scene's own mode;
// - error: for each mode, the difference against a reference (the scene in Phong at
//   4 x 4 supersampling) as a false-colour map, so Gouraud's misshapen highlights and
//   Mach bands show on the user's own scene.
// Each panel is labelled (mode, triangles, time per frame). Built with OpenImageIO's
// ImageBufAlgo (paste, render_text, color_map): no compositor of our own.
#pragma once

#include <string>
#include <vector>

#include "shadecast/scene/scene.h"

namespace shadecast {

enum class SheetKind { modes, terms, error };

struct SheetOptions {
  SheetKind kind = SheetKind::modes;
  std::vector<ShadingMode> modes{ShadingMode::none, ShadingMode::flat, ShadingMode::gouraud,
                                 ShadingMode::phong};
  int threads = 0;
  std::string font = "DejaVuSans";  // fonts-dejavu-core
};

// One labelled panel's numbers, as the sheet prints them (also returned for tests).
struct SheetPanel {
  std::string label;
  double frame_ms = 0;     // pre-pass + trace + shade
  double rmse = 0, max_error = 0;  // error sheets: against the reference, covered pixels
};

// Renders the panels of `scene` (whose desc.shading is changed per panel and restored)
// and writes the sheet to `path` (PNG or JPG; temporary file + rename).
std::vector<SheetPanel> make_sheet(Scene& scene, const SheetOptions& options, const std::string& path);

}  // namespace shadecast
