// The default bound of every validation (docs/validation.md): the largest absolute
// difference, per channel of linear RGB, a compared pixel may have. `shadecast validate
// --max-error`, validate_image / validate_raster (shadecast.h), Python's
// shadecast.validate and the heat map's scale all start from it.
#pragma once

namespace shadecast {

inline constexpr double default_max_error = 1e-4;
// Its decade, 10^-4: the top of the heat map's fixed scale (an image within the bound
// keeps 1e-8 .. 1e-4).
inline constexpr int default_max_error_decade = -4;

}  // namespace shadecast
