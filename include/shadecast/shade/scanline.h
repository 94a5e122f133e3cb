// The lecture's scanline interpolation over a whole projected polygon ("Sombreamento
// de Gouraud": I_4, I_5 along the edges, I_p along the span), as weights on the
// polygon's corners, so the same weights interpolate Gouraud's intensities and Phong's
// normals. Pure functions on plain numbers: the shader calls them for the polygons of
// `polygons: "lecture"`; the tests check them against a reference written from the
// lecture's formulas. A triangle needs none of this (its barycentrics are the same
// weights), and keeps interpolation.h's path.
#pragma once

#include <cstddef>

namespace shadecast {

// A corner or sample on the screen. Any coordinates that differ from pixel coordinates
// by a scale and an offset per axis give the same weights (the rule only takes ratios
// along y, then along x), so the caller may pass the projection's x / w, y / w.
struct ScreenPoint {
  double x, y;
};

// Writes to weights[0, n) the weight of each corner at sample p under the scanline
// rule on the polygon corners[0, n) (any n >= 3; convex, concave, either winding):
//  1. the scan line y = p.y cuts the edges (c_i, c_j) with y_i != y_j and p.y in
//     [min(y_i, y_j), max(y_i, y_j)) (half-open, so a vertex on the line is counted
//     once and a horizontal edge never), each at a point with weights
//     (y_j - p.y) / (y_j - y_i) on c_i and (p.y - y_i) / (y_j - y_i) on c_j  (I_4, I_5);
//  2. those points, sorted by x, pair into spans (even-odd: the inside of a concave
//     polygon is a union of spans); the span that holds p.x gives the sample the
//     weights (x_b - p.x) / (x_b - x_a) of its left end and (p.x - x_a) / (x_b - x_a)
//     of its right end (I_p).
// A sample that rounding puts just outside (above the top vertex, beyond a span's end,
// between two spans) takes the nearest span and is clamped onto it, so the weights are
// always a convex combination. `scratch` holds n entries.
struct ScanlineCrossing {
  double x;
  size_t i, j;  // the edge's corners
  double t;     // weight of c_j; c_i gets 1 - t
};
void scanline_weights(const ScreenPoint* corners, size_t n, ScreenPoint p, double* weights,
                      ScanlineCrossing* scratch);

// The same rule done perspective-correctly: value / w and 1 / w interpolated with the
// screen weights, then divided, i.e. each weight scaled by 1 / w_i and the sum made 1
// (w_i = depth[i], the corner's view depth, OpenGL's clip-space w). Returns false,
// leaving `weights` as they are, where some corner is at or behind the eye (w_i <= 0):
// a rasterizer would clip the polygon there and no screen-space rule exists.
bool perspective_weights(const double* depth, size_t n, double* weights);

}  // namespace shadecast
