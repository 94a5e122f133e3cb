// A false-colour heat map of per-pixel errors on a log scale (inferno: black 1e-8,
// white 1e-4 = validate's default bound, saturating above); a negative entry marks a
// pixel not compared, drawn dark grey. Written by the image plugin (OpenImageIO:
// its colour map) as an 8-bit PNG, temporary file + rename.
#pragma once

#include <string>
#include <vector>

namespace shadecast {

void write_heat_map(const std::string& path, int width, int height, const std::vector<float>& error);

}  // namespace shadecast
