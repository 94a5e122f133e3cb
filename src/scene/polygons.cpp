#include "shadecast/scene/polygons.h"

#include <cmath>
#include <utility>

#include <tbb/parallel_for.h>

namespace shadecast {

Vec3 newell_sum(const Vec3* positions, const uint32_t* corners, size_t n) {
  Vec3 sum{0, 0, 0};
  for (size_t i = 0; i < n; ++i) {
    const Vec3 a = positions[corners[i]], b = positions[corners[(i + 1) % n]];
    sum = sum + Vec3{(a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y)};
  }
  return sum;
}

void triangulate(const std::vector<uint32_t>& poly, const PaddedVector<Vec3>& pos, std::vector<Triangle>& out) {
  const size_t n = poly.size();
  if (n < 3) return;  // not a polygon
  if (n == 3) {
    out.push_back({{poly[0], poly[1], poly[2]}});
    return;
  }
  const Vec3 newell = newell_sum(pos.data(), poly.data(), n);
  const float ax = std::fabs(newell.x), ay = std::fabs(newell.y), az = std::fabs(newell.z);
  const int drop = (ax >= ay && ax >= az) ? 0 : (ay >= az ? 1 : 2);
  const float sign = newell[drop] >= 0 ? 1.0f : -1.0f;
  auto p2 = [&](uint32_t i) {
    const Vec3 p = pos[i];
    switch (drop) {
      case 0: return std::pair<double, double>{p.y, p.z};
      case 1: return std::pair<double, double>{p.z, p.x};
      default: return std::pair<double, double>{p.x, p.y};
    }
  };
  auto orient = [](std::pair<double, double> a, std::pair<double, double> b, std::pair<double, double> c) {
    return (b.first - a.first) * (c.second - a.second) - (b.second - a.second) * (c.first - a.first);
  };

  size_t work = 0;
  constexpr size_t work_bound = size_t(1) << 26;
  std::vector<uint32_t> ring = poly;
  while (ring.size() > 3) {
    bool clipped = false;
    const size_t m = ring.size();
    for (size_t i = 0; i < m && !clipped && work < work_bound; ++i) {
      const uint32_t a = ring[(i + m - 1) % m], b = ring[i], c = ring[(i + 1) % m];
      const auto pa = p2(a), pb = p2(b), pc = p2(c);
      if (sign * orient(pa, pb, pc) <= 0) continue;  // reflex or flat corner
      bool contains = false;
      for (size_t k = 0; k < m && !contains; ++k) {
        const uint32_t q = ring[k];
        if (q == a || q == b || q == c) continue;
        const auto pq = p2(q);
        contains = sign * orient(pa, pb, pq) >= 0 && sign * orient(pb, pc, pq) >= 0 && sign * orient(pc, pa, pq) >= 0;
      }
      work += m;
      if (contains) continue;
      out.push_back({{a, b, c}});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped) {  // no ear (degenerate or self-intersecting), or out of work: a fan
      for (size_t i = 1; i + 1 < ring.size(); ++i) out.push_back({{ring[0], ring[i], ring[i + 1]}});
      return;
    }
  }
  out.push_back({{ring[0], ring[1], ring[2]}});
}

Vec3 polygon_mean(const Mesh& m, uint32_t f) {
  const uint32_t* c = m.polygons.corners_of(f);
  const uint32_t n = m.polygons.corner_count(f);
  DVec3 sum{0, 0, 0};
  for (uint32_t i = 0; i < n; ++i) sum = sum + to_double(m.positions[c[i]]);
  return to_float(DVec3{sum.x / n, sum.y / n, sum.z / n});
}

size_t polygon_count(const std::vector<Mesh>& meshes) {
  size_t n = 0;
  for (const Mesh& m : meshes)
    for (size_t f = 0; f < m.polygons.face_count(); ++f) n += m.polygons.corner_count(uint32_t(f)) > 3;
  return n;
}

void compute_polygon_normals(Mesh& m) {
  MeshPolygons& p = m.polygons;
  p.normals.resize(p.face_count());
  tbb::parallel_for(size_t(0), p.face_count(), [&](size_t f) {
    const uint32_t face = uint32_t(f);
    p.normals[f] = normalize_or(newell_sum(m.positions.data(), p.corners_of(face), p.corner_count(face)), Vec3{0, 0, 0});
  });
}

}  // namespace shadecast
