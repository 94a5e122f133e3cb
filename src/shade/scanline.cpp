#include "shadecast/shade/scanline.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace shadecast {
namespace {

// The crossings of scan line y with the polygon's edges, half-open in y (scanline.h).
size_t crossings_at(const ScreenPoint* c, size_t n, double y, ScanlineCrossing* out) {
  size_t count = 0;
  for (size_t i = 0; i < n; ++i) {
    const size_t j = i + 1 == n ? 0 : i + 1;
    const double yi = c[i].y, yj = c[j].y;
    if (yi == yj || y < std::min(yi, yj) || y >= std::max(yi, yj)) continue;
    const double t = (y - yi) / (yj - yi);
    out[count++] = {c[i].x + t * (c[j].x - c[i].x), i, j, t};
  }
  return count;
}

}  // namespace

void scanline_weights(const ScreenPoint* c, size_t n, ScreenPoint p, double* weights, ScanlineCrossing* scratch) {
  std::fill(weights, weights + n, 0.0);
  double y_min = c[0].y, y_max = c[0].y;
  for (size_t i = 1; i < n; ++i) y_min = std::min(y_min, c[i].y), y_max = std::max(y_max, c[i].y);
  // A sample on or above the top (the half-open rule leaves y_max to no edge) or below
  // the bottom is moved onto the last scan line inside.
  double y = std::clamp(p.y, y_min, y_max);
  if (y >= y_max) y = std::nextafter(y_max, -std::numeric_limits<double>::infinity());
  size_t count = crossings_at(c, n, y, scratch);
  if (count < 2) {  // a polygon with no height: every corner on one line
    for (size_t i = 0; i < n; ++i) weights[i] = 1.0 / double(n);
    return;
  }
  std::sort(scratch, scratch + count, [](const ScanlineCrossing& a, const ScanlineCrossing& b) { return a.x < b.x; });
  // The span holding p.x, or the nearest one.
  size_t best = 0;
  double best_gap = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k + 1 < count; k += 2) {
    const double gap = std::max({scratch[k].x - p.x, p.x - scratch[k + 1].x, 0.0});
    if (gap < best_gap) best = k, best_gap = gap;
  }
  const ScanlineCrossing &a = scratch[best], &b = scratch[best + 1];
  const double s = b.x > a.x ? std::clamp((p.x - a.x) / (b.x - a.x), 0.0, 1.0) : 0.5;
  weights[a.i] += (1 - s) * (1 - a.t);
  weights[a.j] += (1 - s) * a.t;
  weights[b.i] += s * (1 - b.t);
  weights[b.j] += s * b.t;
}

bool perspective_weights(const double* depth, size_t n, double* weights) {
  double sum = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!(depth[i] > 0)) return false;
    sum += weights[i] / depth[i];
  }
  if (!(sum > 0)) return false;
  for (size_t i = 0; i < n; ++i) weights[i] = weights[i] / depth[i] / sum;
  return true;
}

}  // namespace shadecast
