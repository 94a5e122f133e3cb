// A comparison sheet as an image: equal-sized panels side by side under a title line,
// each labelled below. The panels are computed by the core (validate/sheet.h); this is
// only the layout, the labels and the false-colour map, drawn with OpenImageIO's
// ImageBufAlgo (paste, render_text, color_map) in the image plugin.
#pragma once

#include <string>
#include <vector>

namespace shadecast {

struct SheetPanelImage {
  enum class Kind {
    display_rgb,  // 3 floats a pixel, already clamped and sRGB-encoded
    scalar,       // 1 float a pixel in [0, 1], false-coloured (inferno) when drawn
  };
  Kind kind = Kind::display_rgb;
  std::string label;
  std::vector<float> values;  // row 0 at the top
};

struct SheetImage {
  std::string title;
  int panel_width = 0, panel_height = 0;
  std::vector<SheetPanelImage> panels;
  std::string font = "DejaVuSans";  // fonts-dejavu-core
};

// Writes the sheet as an 8-bit PNG or JPG (temporary file + rename). Throws
// std::runtime_error naming the file (a missing font included).
void write_sheet(const std::string& path, const SheetImage& sheet);

}  // namespace shadecast
