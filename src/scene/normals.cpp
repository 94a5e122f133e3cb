// SPDX-License-Identifier: Apache-2.0
#include "scene/normals.h"

#include <array>
#include <atomic>
#include <bit>
#include <charconv>
#include <map>
#include <memory>
#include <tuple>
#include <span>
#include <cmath>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "scene/polygons.h"
#include "scene/thp_buffer.h"

namespace shadecast {

Vec3 face_normal(Vec3 p0, Vec3 p1, Vec3 p2) {
  return normalize_or(cross(p1 - p0, p2 - p0), Vec3{0, 0, 0});
}

std::vector<uint32_t> vertex_material_ids(const Mesh& mesh) {
  std::vector<uint32_t> material_of(mesh.positions.size(), no_index);
  if (mesh.materials.size() == 1) {  // every triangle's is 0: the same result, in parallel
    tbb::parallel_for(size_t(0), mesh.triangles.size(), [&](size_t t) {
      for (uint32_t v : mesh.triangles[t].v) std::atomic_ref<uint32_t>(material_of[v]).store(0, std::memory_order_relaxed);
    });
    return material_of;
  }
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (uint32_t v : mesh.triangles[t].v)
      if (material_of[v] == no_index) material_of[v] = mesh.material_ids[t];
  return material_of;
}

namespace {

// Replaces every zero entry of `normals` with the lecture's N_v: the sum of the unit
// normals of the faces `for_each_face(add)` hands over (add(normal, corners, count),
// in a fixed order: serial, so the sum's rounding does not depend on the thread count),
// gathered per OBJ position, normalised. Zero-area faces contribute nothing.
template <class ForEachFace>
void average_normals(const Mesh& mesh, std::vector<Vec3>& normals, ForEachFace&& for_each_face) {
  std::vector<Vec3> sum(mesh.position_count, Vec3{0, 0, 0});
  std::vector<Vec3> first(mesh.position_count, Vec3{0, 0, 0});
  for_each_face([&](Vec3 n, const uint32_t* corners, uint32_t count) {
    if (n == Vec3{0, 0, 0}) return;
    for (uint32_t i = 0; i < count; ++i) {
      const uint32_t p = mesh.position_id[corners[i]];
      sum[p] = sum[p] + n;
      if (first[p] == Vec3{0, 0, 0}) first[p] = n;
    }
  });
  for (size_t v = 0; v < normals.size(); ++v) {
    if (!(normals[v] == Vec3{0, 0, 0})) continue;
    const uint32_t p = mesh.position_id[v];
    const Vec3 fallback = first[p] == Vec3{0, 0, 0} ? Vec3{0, 0, 1} : first[p];
    normals[v] = normalize_or(sum[p], fallback, cancelled_length2);
  }
}

// The OBJ faces as the per-face rules see them: a face's unit normal (Newell's for a
// polygon, the triangle's own for a triangle face, as the lecture's average counts
// them), its smoothing group, its corners and its triangles (consecutive: the reader
// cuts one face at a time).
struct Faces {
  const Mesh& m;
  bool polygons = !m.polygons.empty();
  std::vector<uint32_t> first_triangle;  // per face, plus one past the end

  explicit Faces(const Mesh& mesh) : m(mesh) {
    const size_t nt = m.triangles.size();
    first_triangle.reserve(obj_face_count(m) + 1);
    for (size_t t = 0; t < nt; ++t)
      if (!polygons || t == 0 || m.polygons.face_of[t] != m.polygons.face_of[t - 1])
        first_triangle.push_back(uint32_t(t));
    first_triangle.push_back(uint32_t(nt));
  }
  size_t count() const { return first_triangle.size() - 1; }
  uint32_t corner_count(size_t f) const { return polygons ? m.polygons.corner_count(uint32_t(f)) : 3; }
  const uint32_t* corners(size_t f) const { return polygons ? m.polygons.corners_of(uint32_t(f)) : m.triangles[f].v; }
  Vec3 normal(size_t f) const {
    return corner_count(f) > 3 ? m.polygons.normals[f] : m.face_normals[first_triangle[f]];
  }
  uint32_t group(size_t f) const { return m.face_groups.empty() ? 1 : m.face_groups[f]; }
};

std::atomic<uint64_t> work_done{0};  // normals_work()

// Items (faces or triangles) per OBJ position, in item order: a compressed table.
struct ByPosition {
  std::vector<uint32_t> start, items;
  std::span<const uint32_t> at(uint32_t p) const { return {items.data() + start[p], items.data() + start[p + 1]}; }
};
template <class ForEachCorner>
ByPosition by_position(uint32_t positions, size_t items, ForEachCorner&& corners_of) {
  ByPosition b;
  b.start.assign(size_t(positions) + 1, 0);
  for (size_t i = 0; i < items; ++i) corners_of(i, [&](uint32_t p) { ++b.start[p + 1]; });
  for (size_t p = 0; p < positions; ++p) b.start[p + 1] += b.start[p];
  b.items.resize(b.start.back());
  std::vector<uint32_t> fill(b.start.begin(), b.start.end() - 1);
  for (size_t i = 0; i < items; ++i) corners_of(i, [&](uint32_t p) { b.items[fill[p]++] = uint32_t(i); });
  return b;
}

// Whether face f's corners average face g's normal under `rule` (a face always counts
// itself).
bool shares_normal(const Faces& faces, NormalsRule rule, double cos_crease, size_t f, size_t g) {
  if (f == g) return true;
  switch (rule.kind) {
    case NormalsRule::Kind::all: return true;
    case NormalsRule::Kind::obj: return faces.group(f) != 0 && faces.group(f) == faces.group(g);
    case NormalsRule::Kind::faces: return false;
    case NormalsRule::Kind::crease: break;
  }
  const Vec3 a = faces.normal(f), b = faces.normal(g);
  return double(a.x) * b.x + double(a.y) * b.y + double(a.z) * b.z >= cos_crease;
}

// N_v over the unit normals `normal_of(item)` of the items at the position that
// `counts(item)` keeps, in item order, with average_normals' fallbacks.
template <class Counts, class NormalOf>
Vec3 selected_average(std::span<const uint32_t> items, Counts&& counts, NormalOf&& normal_of) {
  Vec3 sum{0, 0, 0}, first{0, 0, 0};
  for (uint32_t i : items) {
    if (!counts(i)) continue;
    const Vec3 n = normal_of(i);
    if (n == Vec3{0, 0, 0}) continue;
    sum = sum + n;
    if (first == Vec3{0, 0, 0}) first = n;
  }
  return normalize_or(sum, first == Vec3{0, 0, 0} ? Vec3{0, 0, 1} : first, cancelled_length2);
}

// A crease at a position whose faces take many distinct normals spread wider than the
// crease (a steep cone's apex): each distinct normal counts a different set, and a set's
// float sum in face order cannot be updated from another's, so summing each was
// quadratic. There the sum is exact instead: every normal in fixed point (2^-94 units,
// the same for every set), so a set's sum does not depend on how it is gathered, and a
// kd-tree over the counted normals adds whole subtrees whose normals all pass (or skip
// those that all fail) the crease test, testing one by one only near its boundary. The
// result is the exact sum rounded once; the corners with the same set get the same bits.
class CreaseTree {
 public:
  struct Item {
    Vec3 key, value;  // the crease test reads the key (its face's normal); the sum adds the value
    uint32_t order;   // item order: the first counted is the cancelled sum's fallback
  };
  CreaseTree(std::vector<Item> items, double cos_crease) : items_(std::move(items)), cos_(cos_crease) {
    if (!items_.empty()) build(0, uint32_t(items_.size()));
  }
  // N_v over the items whose key k has dot(a, k) >= cos_crease, with selected_average's fallbacks.
  Vec3 average(Vec3 a, uint64_t& visited) const {
    Sum s;
    if (!nodes_.empty()) add(0, a, s, visited);
    const double unit = 0x1p-94;
    const Vec3 sum{float(double(s.x) * unit), float(double(s.y) * unit), float(double(s.z) * unit)};
    const Vec3 first = s.first == none ? Vec3{0, 0, 1} : items_[s.first_slot].value;
    return normalize_or(sum, first, cancelled_length2);
  }

 private:
  static constexpr uint32_t none = 0xFFFFFFFFu;
  using Fixed = __int128;
  static Fixed fixed(float x) { return Fixed(double(x) * 0x1p94); }  // exact to 2^-94; |x| <= 2
  struct Sum {
    Fixed x = 0, y = 0, z = 0;
    uint32_t first = none, first_slot = 0;
    void add(const Sum& o) {
      x += o.x, y += o.y, z += o.z;
      if (o.first < first) first = o.first, first_slot = o.first_slot;
    }
  };
  struct Node {
    float lo[3], hi[3];  // the keys' bounding box
    Sum sum;
    uint32_t begin, end, left = 0, right = 0;  // items [begin, end); children (0: a leaf)
  };
  static constexpr uint32_t leaf_items = 8;

 public:
  // The item visits of building a tree of n items: n per level.
  static uint64_t build_work(size_t n) {
    uint64_t work = 0;
    for (size_t level = n; level > leaf_items; level /= 2) work += n;
    return work + n;
  }

 private:

  uint32_t build(uint32_t begin, uint32_t end) {
    const uint32_t id = uint32_t(nodes_.size());
    nodes_.push_back({});
    Node n{};
    n.begin = begin, n.end = end;
    for (int k = 0; k < 3; ++k) n.lo[k] = HUGE_VALF, n.hi[k] = -HUGE_VALF;
    for (uint32_t i = begin; i < end; ++i) {
      const Item& it = items_[i];
      const float key[3] = {it.key.x, it.key.y, it.key.z};
      for (int k = 0; k < 3; ++k) n.lo[k] = std::min(n.lo[k], key[k]), n.hi[k] = std::max(n.hi[k], key[k]);
    }
    if (end - begin <= leaf_items) {
      for (uint32_t i = begin; i < end; ++i)
        n.sum.add({fixed(items_[i].value.x), fixed(items_[i].value.y), fixed(items_[i].value.z), items_[i].order, i});
    } else {
      int axis = 0;
      for (int k = 1; k < 3; ++k) axis = n.hi[k] - n.lo[k] > n.hi[axis] - n.lo[axis] ? k : axis;
      const uint32_t mid = begin + (end - begin) / 2;
      const auto coord = [axis](const Item& it) { return axis == 0 ? it.key.x : axis == 1 ? it.key.y : it.key.z; };
      std::nth_element(items_.begin() + begin, items_.begin() + mid, items_.begin() + end,
                       [&](const Item& a, const Item& b) {
                         return coord(a) < coord(b) || (coord(a) == coord(b) && a.order < b.order);
                       });
      n.left = build(begin, mid);
      n.right = build(mid, end);
      n.sum = nodes_[n.left].sum;  // exact, so the children's sums are the node's
      n.sum.add(nodes_[n.right].sum);
    }
    nodes_[id] = n;
    return id;
  }

  // Whether item key k passes, written as shares_normal writes it (the same rounding).
  bool passes(Vec3 a, Vec3 k) const { return double(a.x) * k.x + double(a.y) * k.y + double(a.z) * k.z >= cos_; }

  void add(uint32_t id, Vec3 a, Sum& s, uint64_t& visited) const {
    const Node& n = nodes_[id];
    ++visited;
    // dot(a, k) over the box: its least and greatest corner values, with a margin far
    // above the test's rounding (products of floats are exact in double; |dot| <= 3).
    const double av[3] = {a.x, a.y, a.z};
    double lo = 0, hi = 0;
    for (int k = 0; k < 3; ++k) {
      lo += std::min(av[k] * n.lo[k], av[k] * n.hi[k]);
      hi += std::max(av[k] * n.lo[k], av[k] * n.hi[k]);
    }
    constexpr double margin = 1e-9;
    if (hi < cos_ - margin) return;
    if (lo >= cos_ + margin) return s.add(n.sum);
    if (n.left) {
      add(n.left, a, s, visited);
      add(n.right, a, s, visited);
      return;
    }
    for (uint32_t i = n.begin; i < n.end; ++i) {
      ++visited;
      const Item& it = items_[i];
      if (passes(a, it.key)) s.add({fixed(it.value.x), fixed(it.value.y), fixed(it.value.z), it.order, i});
    }
  }

  std::vector<Item> items_;
  std::vector<Node> nodes_;
  double cos_;
};

// The per-face rules in linear time at any valence. A corner's N_v is the sum, in item
// order, of the normals of the faces at its position it shares a normal with; scanning
// every face there for every corner was quadratic in the valence (a 100k-triangle fan:
// 37 s). Corners whose counted faces are the same set get the same bits, so at a busy
// position the sum is computed once per set and reused: one set per smoothing group
// (`obj`), one per distinct face normal (crease: whether g counts depends on f only
// through f's normal, when f counts itself by the test), one for the whole position when
// every pair of its normals is provably within the crease, and a face's own corners alone
// (`faces`, group 0). Nothing is summed differently, so every bit is as before; a small
// valence is still scanned (cheaper than a lookup).
class CornerNormals {
 public:
  static constexpr size_t busy = 32;  // faces at a position from which sets are shared

  CornerNormals(const Faces& faces, NormalsRule rule, const ByPosition& face_at, const ByPosition& triangle_at)
      : faces_(faces),
        rule_(rule),
        cos_crease_(std::cos(double(rule.crease_deg) * 3.14159265358979323846 / 180.0)),
        face_at_(face_at),
        triangle_at_(triangle_at) {}

  // The normals (polygons counted, triangles counted) of face f's corner at position p.
  std::pair<Vec3, Vec3> at(size_t f, uint32_t p) {
    const Vec3 n = faces_.normal(f);
    using K = NormalsRule::Kind;
    const bool own = rule_.kind == K::faces || (rule_.kind == K::obj && faces_.group(f) == 0) ||
                     (rule_.kind == K::crease && n == Vec3{0, 0, 0} && cos_crease_ > 0);
    if (own) return own_average(f, p);
    if (face_at_.at(p).size() < busy) return scan(f, p);
    std::array<uint32_t, 5> key{p, 0, 0, 0, 0};
    if (rule_.kind == K::obj) {
      key[1] = 1, key[2] = faces_.group(f);
    } else if (n != Vec3{0, 0, 0} && all_within_crease(p)) {
      key[1] = 2;
    } else if (dot(n, n) >= cos_crease_) {
      key[1] = 3, key[2] = std::bit_cast<uint32_t>(n.x), key[3] = std::bit_cast<uint32_t>(n.y),
      key[4] = std::bit_cast<uint32_t>(n.z);
      if (const CreaseTrees* trees = crease_trees(p)) {
        const auto [it, fresh] = shared_.try_emplace(key);
        if (fresh) it->second = {trees->faces.average(n, visited_), trees->triangles.average(n, visited_)};
        if (fresh && !faces_.polygons) it->second.second = it->second.first;
        return it->second;
      }
    } else {
      return scan(f, p);  // a crease so small a face fails its own test: its set is its own
    }
    const auto [it, fresh] = shared_.try_emplace(key);
    if (fresh) it->second = scan(f, p);
    return it->second;
  }

  // Items the sums and checks visited: linear in the corners at any valence.
  uint64_t items_visited() const { return visited_; }

 private:
  static double dot(Vec3 a, Vec3 b) { return double(a.x) * b.x + double(a.y) * b.y + double(a.z) * b.z; }

  template <class Counts>
  std::pair<Vec3, Vec3> sums(uint32_t p, Counts&& counts_face) {
    const Mesh& m = faces_.m;
    visited_ += face_at_.at(p).size();
    const Vec3 normal =
        selected_average(face_at_.at(p), counts_face, [&](uint32_t g) { return faces_.normal(g); });
    if (!faces_.polygons) return {normal, normal};
    visited_ += triangle_at_.at(p).size();
    const Vec3 triangle = selected_average(
        triangle_at_.at(p), [&](uint32_t t) { return counts_face(m.polygons.face_of[t]); },
        [&](uint32_t t) { return m.face_normals[t]; });
    return {normal, triangle};
  }

  std::pair<Vec3, Vec3> scan(size_t f, uint32_t p) {
    return sums(p, [&](uint32_t g) { return shares_normal(faces_, rule_, cos_crease_, f, g); });
  }

  // Only f counts: its entries at p in item order are its own corners (and triangles)
  // there, so they are found among them rather than among every face at p.
  std::pair<Vec3, Vec3> own_average(size_t f, uint32_t p) {
    const Mesh& m = faces_.m;
    own_faces_.clear();
    own_triangles_.clear();
    for (uint32_t i = 0; i < faces_.corner_count(f); ++i)
      if (m.position_id[faces_.corners(f)[i]] == p) own_faces_.push_back(uint32_t(f));
    if (faces_.polygons)
      for (uint32_t t = faces_.first_triangle[f]; t < faces_.first_triangle[f + 1]; ++t)
        for (uint32_t v : m.triangles[t].v)
          if (m.position_id[v] == p) own_triangles_.push_back(t);
    visited_ += own_faces_.size() + own_triangles_.size();
    const auto all = [](uint32_t) { return true; };
    const Vec3 normal = selected_average(own_faces_, all, [&](uint32_t g) { return faces_.normal(g); });
    if (!faces_.polygons) return {normal, normal};
    return {normal, selected_average(own_triangles_, all, [&](uint32_t t) { return m.face_normals[t]; })};
  }

  // Whether every two non-zero face normals at p pass the crease test, proved from each
  // one's angle to the first (at most twice the largest, by the triangle inequality),
  // with margins for the rounding of the test itself; false when unsure. Once per position.
  bool all_within_crease(uint32_t p) {
    const auto [it, fresh] = within_.try_emplace(p, false);
    if (!fresh) return it->second;
    visited_ += face_at_.at(p).size();
    DVec3 ref{0, 0, 0};
    double widest = 0, min2 = 2, max2 = 0;
    for (uint32_t g : face_at_.at(p)) {
      const Vec3 n = faces_.normal(g);
      if (n == Vec3{0, 0, 0}) continue;
      const double len2 = dot(n, n), len = std::sqrt(len2);
      min2 = std::min(min2, len2), max2 = std::max(max2, len2);
      const DVec3 u{n.x / len, n.y / len, n.z / len};
      if (ref.x == 0 && ref.y == 0 && ref.z == 0) ref = u;
      const double chord = std::sqrt((u.x - ref.x) * (u.x - ref.x) + (u.y - ref.y) * (u.y - ref.y) +
                                     (u.z - ref.z) * (u.z - ref.z));
      widest = std::max(widest, 2 * std::asin(std::min(1.0, chord / 2)));
    }
    const double pair = std::min(3.14159265358979323846, 2 * widest + 1e-6);
    const double c = std::cos(pair);
    it->second = (c >= 0 ? min2 * c : max2 * c) - 1e-12 >= cos_crease_;
    return it->second;
  }

  // The position's trees, where its faces have more than `busy` distinct normals
  // (CreaseTree; fewer are each summed in face order, as before); null otherwise.
  struct CreaseTrees {
    CreaseTree faces, triangles;
  };
  const CreaseTrees* crease_trees(uint32_t p) {
    const auto [it, fresh] = trees_.try_emplace(p);
    if (!fresh) return it->second.get();
    const std::span<const uint32_t> at = face_at_.at(p);
    visited_ += at.size();
    std::unordered_set<std::array<uint32_t, 3>, NormalBits> distinct;
    for (uint32_t g : at) {
      const Vec3 n = faces_.normal(g);
      distinct.insert({std::bit_cast<uint32_t>(n.x), std::bit_cast<uint32_t>(n.y), std::bit_cast<uint32_t>(n.z)});
      if (distinct.size() > busy) break;
    }
    if (distinct.size() <= busy) return nullptr;
    const Mesh& m = faces_.m;
    std::vector<CreaseTree::Item> faces, triangles;
    for (uint32_t i = 0; i < at.size(); ++i)
      if (const Vec3 n = faces_.normal(at[i]); n != Vec3{0, 0, 0}) faces.push_back({n, n, i});
    if (faces_.polygons) {
      const std::span<const uint32_t> tri = triangle_at_.at(p);
      for (uint32_t i = 0; i < tri.size(); ++i)
        if (const Vec3 n = m.face_normals[tri[i]]; n != Vec3{0, 0, 0})
          triangles.push_back({faces_.normal(m.polygons.face_of[tri[i]]), n, i});
    }
    visited_ += CreaseTree::build_work(faces.size()) + CreaseTree::build_work(triangles.size());
    it->second = std::make_unique<CreaseTrees>(
        CreaseTrees{CreaseTree(std::move(faces), cos_crease_), CreaseTree(std::move(triangles), cos_crease_)});
    return it->second.get();
  }
  struct NormalBits {
    size_t operator()(const std::array<uint32_t, 3>& b) const {
      return (size_t(b[0]) * 0x9E3779B97F4A7C15ull) ^ (size_t(b[1]) * 0xC2B2AE3D27D4EB4Full) ^ b[2];
    }
  };

  const Faces& faces_;
  NormalsRule rule_;
  double cos_crease_;
  const ByPosition& face_at_;
  const ByPosition& triangle_at_;
  struct KeyHash {
    size_t operator()(const std::array<uint32_t, 5>& k) const {
      uint64_t h = 0;
      for (uint32_t x : k) h = (h ^ x) * 0x9E3779B97F4A7C15ull;
      return size_t(h ^ (h >> 31));
    }
  };
  std::unordered_map<std::array<uint32_t, 5>, std::pair<Vec3, Vec3>, KeyHash> shared_;
  std::unordered_map<uint32_t, bool> within_;
  std::unordered_map<uint32_t, std::unique_ptr<CreaseTrees>> trees_;
  std::vector<uint32_t> own_faces_, own_triangles_;
  uint64_t visited_ = 0;
};

// A vertex as the per-face rules make it: an old vertex with the normals one face gives
// it (polygons counted, triangles counted).
struct SplitVertex {
  uint32_t old;
  Vec3 normal, triangle_normal;
};

// The mesh's vertices renumbered so that each is one (old vertex, normals) pair, in the
// order the faces first use them; triangles and polygon corners follow. Pairs are found
// by hash, with float equality as before (+0 and -0 alike, NaN never equal): walking
// every pair made for the old vertex was quadratic where the normals all differ (the
// apex of a fan under `faces`: 18 s for 100k triangles).
class VertexSplit {
 public:
  explicit VertexSplit(Mesh& m) : m_(m) {}

  uint32_t vertex(const SplitVertex& v) {
    const auto nan = [](Vec3 a) { return a.x != a.x || a.y != a.y || a.z != a.z; };
    if (nan(v.normal) || nan(v.triangle_normal)) return make(v, false);
    // Open addressing over made_ (linear probing, at most half full): the ids are made
    // in the same order as before; only the lookup is cheaper than a node per vertex.
    if (2 * (made_.size() + 1) > slots_.size()) grow();
    const size_t mask = slots_.size() - 1;
    for (size_t i = Hash{}(v) & mask;; i = (i + 1) & mask) {
      if (slots_[i] == empty) {
        slots_[i] = uint32_t(made_.size());
        return make(v);
      }
      if (Same{}(made_[slots_[i]], v)) return slots_[i];
    }
  }

  // Replaces the mesh's per-vertex arrays with the split ones.
  void apply(bool keep_triangle_normals) {
    PaddedVector<Vec3> positions;
    std::vector<Vec3> normals, triangle_normals;
    std::vector<uint32_t> position_id;
    std::vector<TexCoord> uvs;
    positions.reserve(made_.size());
    for (const SplitVertex& v : made_) {
      positions.push_back(m_.positions[v.old]);
      normals.push_back(v.normal);
      if (keep_triangle_normals) triangle_normals.push_back(v.triangle_normal);
      position_id.push_back(m_.position_id[v.old]);
      if (!m_.uvs.empty()) uvs.push_back(m_.uvs[v.old]);
    }
    m_.positions = std::move(positions);
    m_.normals = std::move(normals);
    m_.triangle_normals = std::move(triangle_normals);
    m_.position_id = std::move(position_id);
    m_.uvs = std::move(uvs);
  }

 private:
  uint32_t make(const SplitVertex& v, bool hashed = true) {
    made_.push_back(v);
    hashed_.push_back(hashed);
    return uint32_t(made_.size() - 1);
  }
  struct Hash {
    static size_t bits(float f) { return std::bit_cast<uint32_t>(f == 0 ? 0.0f : f); }  // -0 as +0
    size_t operator()(const SplitVertex& v) const {
      size_t h = v.old;
      for (float f : {v.normal.x, v.normal.y, v.normal.z, v.triangle_normal.x, v.triangle_normal.y,
                      v.triangle_normal.z})
        h = h * 0x9E3779B97F4A7C15ull + bits(f);
      return h ^ (h >> 29);
    }
  };
  struct Same {
    bool operator()(const SplitVertex& a, const SplitVertex& b) const {
      return a.old == b.old && a.normal == b.normal && a.triangle_normal == b.triangle_normal;
    }
  };
  static constexpr uint32_t empty = 0xFFFFFFFFu;
  // Twice the slots, every made vertex (NaN ones are never looked up) placed again.
  void grow() {
    slots_.assign(std::max<size_t>(64, 2 * slots_.size()), empty);
    const size_t mask = slots_.size() - 1;
    for (uint32_t id = 0; id < made_.size(); ++id) {
      if (!hashed_[id]) continue;
      size_t i = Hash{}(made_[id]) & mask;
      while (slots_[i] != empty) i = (i + 1) & mask;
      slots_[i] = id;
    }
  }
  Mesh& m_;
  std::vector<uint32_t> slots_;
  std::vector<SplitVertex> made_;
  std::vector<bool> hashed_;  // per made vertex: in slots_ (not NaN)
};

// The per-face rules (normals.h): each face's corners get the average over the faces
// they share a normal with, and vertices are split where faces disagree.
void per_face_normals(Mesh& m, NormalsRule rule) {
  const Faces faces(m);
  const ByPosition face_at = by_position(m.position_count, faces.count(), [&](size_t f, auto&& add) {
    for (uint32_t i = 0; i < faces.corner_count(f); ++i) add(m.position_id[faces.corners(f)[i]]);
  });
  ByPosition triangle_at;
  if (faces.polygons)
    triangle_at = by_position(m.position_count, m.triangles.size(), [&](size_t t, auto&& add) {
      for (uint32_t v : m.triangles[t].v) add(m.position_id[v]);
    });
  const std::vector<Vec3> given = m.normals;  // a zero entry: no `vn`
  CornerNormals corner(faces, rule, face_at, triangle_at);
  VertexSplit split(m);
  std::vector<uint32_t> made, corners;  // per corner of the face at hand
  std::unordered_map<uint32_t, uint32_t> made_of;  // a large face's corners: old vertex -> new
  for (size_t f = 0; f < faces.count(); ++f) {
    const uint32_t n = faces.corner_count(f);
    const uint32_t* old = faces.corners(f);
    made.resize(n);
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t v = old[i];
      SplitVertex sv{v, given[v], given[v]};
      if (given[v] == Vec3{0, 0, 0}) std::tie(sv.normal, sv.triangle_normal) = corner.at(f, m.position_id[v]);
      made[i] = split.vertex(sv);
    }
    // The face's triangles use its corners: each triangle vertex is the new vertex of
    // the face's corner it was (a linear search for a small face, a table for a large one).
    const bool large = n > 16;
    if (large) {
      made_of.clear();
      for (uint32_t i = 0; i < n; ++i) made_of.emplace(old[i], made[i]);
    }
    corners.assign(old, old + n);
    for (uint32_t t = faces.first_triangle[f]; t < faces.first_triangle[f + 1]; ++t)
      for (uint32_t& v : m.triangles[t].v) {
        if (large) {
          v = made_of.at(v);
          continue;
        }
        uint32_t i = 0;
        while (corners[i] != v) ++i;
        v = made[i];
      }
    if (faces.polygons) std::copy(made.begin(), made.end(), m.polygons.corners.begin() + m.polygons.corner_start[f]);
  }
  split.apply(faces.polygons);
  work_done += corner.items_visited();
}

bool rule_reads_faces(const Mesh& m, NormalsRule rule) {
  return rule.kind == NormalsRule::Kind::faces || rule.kind == NormalsRule::Kind::crease ||
         (rule.kind == NormalsRule::Kind::obj && !m.face_groups.empty());
}

}  // namespace

uint64_t normals_work() { return work_done.load(); }

// Face, polygon and vertex normals; the vertex materials follow (prepare_mesh).
static void prepare_normals(Mesh& mesh, bool vertex_normals, NormalsRule rule);

void prepare_mesh(Mesh& mesh, bool vertex_normals, NormalsRule rule) {
  prepare_normals(mesh, vertex_normals, rule);
  mesh.vertex_materials = vertex_material_ids(mesh);  // after any split of the vertices
  mesh.textured = false;
  for (size_t i = 0; i < mesh.material_maps.size(); ++i)
    mesh.textured = mesh.textured || (mesh.material_in_use[i] && mesh.material_maps[i].any());
}

static void prepare_normals(Mesh& mesh, bool vertex_normals, NormalsRule rule) {
  mesh.material_in_use.assign(mesh.materials.size(), false);
  for (uint32_t id : mesh.material_ids) mesh.material_in_use[id] = true;
  const size_t nt = mesh.triangles.size();
  obj::resize_faulted_in(mesh.face_normals, nt);  // then written in parallel
  tbb::parallel_for(size_t(0), nt, [&](size_t t) {
    const Triangle& tri = mesh.triangles[t];
    mesh.face_normals[t] =
        face_normal(mesh.positions[tri.v[0]], mesh.positions[tri.v[1]], mesh.positions[tri.v[2]]);
  });

  if (!mesh.polygons.empty()) compute_polygon_normals(mesh);

  if (!vertex_normals) {  // flat and none never read them: no averaging, no memory
    std::vector<Vec3>().swap(mesh.normals);
    return;
  }
  bool any_missing = false;
  for (const Vec3& n : mesh.normals) any_missing = any_missing || n == Vec3{0, 0, 0};
  if (!any_missing) return;

  if (rule_reads_faces(mesh, rule)) {
    per_face_normals(mesh, rule);
  } else if (!mesh.polygons.empty()) {
    // The lecture's N_v counts each polygon once at each of its corners; rendering
    // `polygons: "triangles"` counts each triangle instead (mesh.h, triangle_normals).
    mesh.triangle_normals = mesh.normals;
    average_normals(mesh, mesh.triangle_normals, [&](auto&& add) {
      for (size_t t = 0; t < nt; ++t) add(mesh.face_normals[t], mesh.triangles[t].v, 3);
    });
    average_normals(mesh, mesh.normals, [&](auto&& add) {
      const MeshPolygons& p = mesh.polygons;
      for (size_t t = 0; t < nt; ++t) {
        const uint32_t f = p.face_of[t];
        if (t > 0 && p.face_of[t - 1] == f) continue;  // a polygon once, at its first triangle
        if (p.corner_count(f) == 3) add(mesh.face_normals[t], mesh.triangles[t].v, 3);
        else add(p.normals[f], p.corners_of(f), p.corner_count(f));
      }
    });
  } else {
    average_normals(mesh, mesh.normals, [&](auto&& add) {
      for (size_t t = 0; t < nt; ++t) add(mesh.face_normals[t], mesh.triangles[t].v, 3);
    });
  }
}

}  // namespace shadecast
