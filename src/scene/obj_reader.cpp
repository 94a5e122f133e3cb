// The strict, parallel OBJ reader (docs/obj.md).
//
// 1. The text is cut at line ends into chunks; TBB tasks parse them independently into
//    per-chunk arrays: `v` in double, `vn` in float, face corners as 0-based indices
//    (a relative index is kept aside with its chunk-local target), `usemtl`/`mtllib`
//    events, skipped-statement counts, and the greatest index / smallest relative target
//    of each kind. A syntax error stops its chunk; the first failed chunk in file order
//    gives the message, so which error is reported does not depend on the chunking.
// 2. Prefix counts over the chunks give every chunk its global `v`/`vn`/`vt` offsets;
//    index ranges are checked against them (the chunk of the first bad index is parsed
//    again, sequentially, to name its line), relative indices are resolved, the MTL files
//    loaded and `usemtl` names resolved.
// 3. The bounding-box centre (an order-independent min/max), positions relative to it in
//    float and unit `vn` are computed per chunk in parallel; the doubles are freed.
// 4. One sequential pass over the faces in file order deduplicates (v, vn, material)
//    corners into vertices (first-seen numbering) and triangulates each face, as
//    tinyobjloader (the tests' oracle) numbers and cuts them.
#include "scene/obj_reader.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <climits>
#include <cstdint>
#include <new>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include <filesystem>

#include <sys/mman.h>
#include <unistd.h>

#include <fmt/format.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "shadecast/base/error.h"
#include "scene/mtl_reader.h"
#include "scene/polygons.h"
#include "scene/text_scan.h"

namespace shadecast {
namespace {

using namespace text;

constexpr uint32_t none = 0xFFFFFFFFu;
enum Kind { kv = 0, kvn = 1, kvt = 2 };
constexpr const char* kind_name[3] = {"vertex", "normal", "texture coordinate"};
constexpr const char* kind_lines[3] = {"`v`", "`vn`", "`vt`"};

struct LocalError {
  size_t line, column;
  std::string message;
};

// A relative (negative) index of a face corner, resolved once the prefix counts are
// known. 8 bytes: a chunk holds at most 1 GiB (so fewer than 2^32 corners) and a file at
// most 2^31 - 1 `v` / `vn` lines, so a valid target fits in 32 bits (an invalid one is
// caught through Chunk::min_target, which is exact).
struct Relative {
  uint32_t slot;   // index into corner_v / corner_vn
  int32_t target;  // chunk-local 0-based target: local count + index (may be negative)
};
struct Usemtl {
  size_t face;  // chunk-local face number it applies from
  std::string name;
  size_t line;  // chunk-local
};
struct Mtllib {
  std::vector<std::string> names;
  size_t line;
};
// An `s` line: the smoothing group of the faces from chunk-local face `face` on.
struct Smoothing {
  size_t face;
  uint32_t group;  // 0: off
};
struct SkipCount {
  std::string kind;
  size_t count;
};

// Counts a skipped statement by its keyword (is_keyword; any other first token counts
// under "", never quoted), in order of first appearance. Every kind is kept per chunk (so the merged counts and their order do
// not depend on the chunking); the warnings name the first 32 and lump the rest.
struct SkipCounts {
  std::vector<SkipCount> list;
  std::unordered_map<std::string, size_t> index;
  void add(std::string_view kind, size_t n = 1) {
    std::string key(is_keyword(kind) ? kind.substr(0, 24) : std::string_view());
    auto [it, fresh] = index.try_emplace(key, list.size());
    if (fresh) list.push_back({std::move(key), 0});
    list[it->second].count += n;
  }
};

// A growable array in its own anonymous mapping, advised for transparent huge pages.
// The parse's arrays are written once, front to back: on this project's virtual machines
// a first touch of a 4 KiB page costs about 10 us, so a million-triangle file's 30,000
// page faults were most of its load; in 2 MiB pages they are a few dozen. Grows by
// mremap (no copy). Only what is written becomes resident (in 2 MiB steps).
template <class T>
class ThpBuffer {
 public:
  ThpBuffer() = default;
  ThpBuffer(const ThpBuffer&) = delete;
  ThpBuffer& operator=(const ThpBuffer&) = delete;
  ~ThpBuffer() { release(); }

  size_t size() const { return size_; }
  T* data() { return data_; }
  const T* data() const { return data_; }
  T& operator[](size_t i) { return data_[i]; }
  const T& operator[](size_t i) const { return data_[i]; }
  void push_back(const T& x) {
    if (size_ == capacity_) grow(size_ + 1);
    data_[size_++] = x;
  }
  void reserve(size_t n) {
    if (n > capacity_) grow(n);
  }
  // Whether to use 2 MiB pages (before the first element; a small file's load does not:
  // each touched huge page is 2 MiB resident).
  void use_huge_pages(bool on) { huge_ = on; }
  // Size n; the new elements are whatever the mapping holds (zero where never written).
  void resize_for_overwrite(size_t n) {
    if (n > capacity_) grow(n);
    size_ = n;
  }
  void release() {
    if (data_) ::munmap(data_, bytes_);
    data_ = nullptr;
    size_ = capacity_ = bytes_ = 0;
  }

 private:
  static constexpr size_t huge = size_t(2) << 20, small = size_t(64) << 10;
  void grow(size_t need) {
    // Huge pages: at least 2 MiB, 2 MiB-aligned, in 2 MiB steps. Otherwise (a small
    // file, use_huge_pages(false)) 64 KiB steps and 4 KiB pages.
    const size_t step = huge_ ? huge : small;
    const size_t want = std::max({need * sizeof(T), 2 * bytes_, step});
    const size_t bytes = (want + step - 1) / step * step;
    void* p;
    if (!data_ && huge_) {
      // Over-map by 2 MiB and trim, so the array starts on a huge-page boundary.
      void* raw = ::mmap(nullptr, bytes + huge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
      if (raw == MAP_FAILED) throw std::bad_alloc();
      const uintptr_t a = (uintptr_t(raw) + huge - 1) & ~uintptr_t(huge - 1);
      if (a > uintptr_t(raw)) ::munmap(raw, a - uintptr_t(raw));
      const uintptr_t tail = uintptr_t(raw) + bytes + huge - (a + bytes);
      if (tail) ::munmap(reinterpret_cast<void*>(a + bytes), tail);
      p = reinterpret_cast<void*>(a);
    } else if (!data_) {
      p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
      if (p == MAP_FAILED) throw std::bad_alloc();
    } else {
      p = ::mremap(data_, bytes_, bytes, MREMAP_MAYMOVE);
      if (p == MAP_FAILED) throw std::bad_alloc();
    }
    if (huge_) ::madvise(p, bytes, MADV_HUGEPAGE);
    data_ = static_cast<T*>(p);
    bytes_ = bytes;
    capacity_ = bytes / sizeof(T);
  }

  bool huge_ = true;
  T* data_ = nullptr;
  size_t size_ = 0, capacity_ = 0, bytes_ = 0;
};

// A chunk's run of elements in its thread's buffer (a thread parses a chunk from start
// to end, so the run is contiguous). Pointers into it are stable once parsing is done.
template <class T>
struct Span {
  ThpBuffer<T>* buffer = nullptr;
  size_t first = 0, count = 0;
  void open(ThpBuffer<T>& b) {
    buffer = &b;
    first = b.size();
    count = 0;
  }
  void push_back(const T& x) {
    buffer->push_back(x);
    ++count;
  }
  size_t size() const { return count; }
  bool empty() const { return count == 0; }
  T& operator[](size_t i) { return (*buffer)[first + i]; }
  const T& operator[](size_t i) const { return (*buffer)[first + i]; }
  const T* begin() const { return count ? buffer->data() + first : nullptr; }
  const T* end() const { return count ? buffer->data() + first + count : nullptr; }
};

// Each parse thread's arrays, shared by the chunks it parses.
struct ThreadStore {
  ThpBuffer<double> v;
  ThpBuffer<float> vn, vt;
  ThpBuffer<uint32_t> corner_v, corner_vn, corner_vt, face_size;
};

// Advises the whole 2 MiB pages inside an array the reader is about to fill (the Mesh's
// own vectors, from the heap) for transparent huge pages.
void advise_huge(const void* p, size_t bytes) {
  constexpr uintptr_t huge = uintptr_t(2) << 20;
  const uintptr_t lo = (uintptr_t(p) + huge - 1) & ~(huge - 1), hi = (uintptr_t(p) + bytes) & ~(huge - 1);
  if (hi > lo) ::madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
}

struct Chunk {
  const char* begin = nullptr;
  const char* end = nullptr;
  size_t file_bytes = 0;  // the whole text's size
  Span<double> v;  // x y z per `v`
  Span<float> vn;  // x y z per `vn`, float(double) as tinyobjloader converts (the oracle)
  uint64_t vt = 0;
  Span<float> uv;  // u v per `vt` (w dropped), float(double)
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};  // bounding box of this chunk's `v`
  Span<uint32_t> corner_v, corner_vn, face_size;
  // The corners' `vt`, only from the chunk's first corner that names one (earlier
  // corners read as none): a file without `vt` corners stores nothing.
  Span<uint32_t> corner_vt;
  std::vector<Relative> relative_v, relative_vn, relative_vt;
  std::vector<Usemtl> usemtl;
  std::vector<Mtllib> mtllib;
  std::vector<Smoothing> smoothing;
  SkipCounts skips;
  uint64_t colours = 0;  // `v` lines carrying r g b
  uint64_t max_index[3] = {0, 0, 0};
  int64_t min_target[3] = {0, 0, 0};
  size_t lines = 0;
  bool failed = false;
  LocalError error;
};

// Where the index checks of a second, checking parse of a chunk stand.
struct Ranges {
  uint64_t prefix[3];
  uint64_t total[3];
};

// Statements of the OBJ format the renderer does not use, and why.
struct Skipped {
  const char* kind;
  const char* why;
};
constexpr Skipped skipped_kinds[] = {
    {"vt", "texture coordinates: the renderer does not texture; checked, then unused"},
    {"l", "lines: only faces are rendered"},
    {"p", "points: only faces are rendered"},
    {"vp", "free-form geometry is not tessellated"}, {"cstype", "free-form geometry is not tessellated"},
    {"deg", "free-form geometry is not tessellated"}, {"bmat", "free-form geometry is not tessellated"},
    {"step", "free-form geometry is not tessellated"}, {"curv", "free-form geometry is not tessellated"},
    {"curv2", "free-form geometry is not tessellated"}, {"surf", "free-form geometry is not tessellated"},
    {"parm", "free-form geometry is not tessellated"}, {"trim", "free-form geometry is not tessellated"},
    {"hole", "free-form geometry is not tessellated"}, {"scrv", "free-form geometry is not tessellated"},
    {"sp", "free-form geometry is not tessellated"}, {"end", "free-form geometry is not tessellated"},
    {"con", "free-form geometry is not tessellated"},
    {"mg", "display and render attributes are not used"}, {"bevel", "display and render attributes are not used"},
    {"c_interp", "display and render attributes are not used"},
    {"d_interp", "display and render attributes are not used"}, {"lod", "display and render attributes are not used"},
    {"usemap", "texture maps are not used"}, {"maplib", "texture maps are not used"},
    {"shadow_obj", "display and render attributes are not used"},
    {"trace_obj", "display and render attributes are not used"},
    {"ctech", "free-form geometry is not tessellated"}, {"stech", "free-form geometry is not tessellated"},
    {"call", "file inclusion is not supported"}, {"csh", "shell commands are not run"},
    {"vw", "skin weights (a tinyobjloader extension) are not used"},
};

std::string unquoted(const std::string& s) {
  const std::string q = quote(s.data(), s.data() + s.size());
  return q.substr(1, q.size() - 2);
}

// Parses [c.begin, c.end). With `check`, every index is also checked against the
// global counts (the error path: finds the line of the first bad index). The hot paths
// (numbers, face corners) are inline; every message is built in a cold function.
class ChunkParser {
 public:
  ChunkParser(Chunk& c, const Ranges* check, ThreadStore* store)
      : c_(c), check_(check), p_(c.begin), end_(c.end), line_start_(c.begin) {
    if (store) {
      // A thread's first chunk decides its arrays' pages: huge ones for a big file.
      if (store->corner_v.data() == nullptr && store->v.data() == nullptr && store->vn.data() == nullptr &&
          store->face_size.data() == nullptr) {
        const bool big = c.file_bytes >= (size_t(8) << 20);
        store->v.use_huge_pages(big);
        store->vn.use_huge_pages(big);
        store->corner_v.use_huge_pages(big);
        store->corner_vn.use_huge_pages(big);
        store->face_size.use_huge_pages(big);
        store->vt.use_huge_pages(big);
        store->corner_vt.use_huge_pages(big);
      }
      c.v.open(store->v);
      c.vn.open(store->vn);
      c.corner_v.open(store->corner_v);
      c.corner_vn.open(store->corner_vn);
      c.face_size.open(store->face_size);
      c.uv.open(store->vt);
      c.corner_vt.open(store->corner_vt);
    }
  }

  void run() {
    while (p_ < end_) {
      ++line_;
      line_start_ = p_;
      const std::string_view keyword = keyword_at(p_, end_);
      const char* const kw = keyword.data();
      const size_t n = keyword.size();
      if (n == 0 || kw[0] == '#') {
        p_ = line_end(p_, end_);
      } else if (n == 1 && kw[0] == 'f') {
        face(kw);
      } else if (n == 1 && kw[0] == 'v') {
        vertex(kw);
      } else if (n == 2 && kw[0] == 'v' && kw[1] == 'n') {
        double x[3];
        reals("vn", x, 3, 3, "x y z");
        if (!check_)
          for (int i = 0; i < 3; ++i) c_.vn.push_back(float(x[i]));
        ++count_[kvn];
      } else if (n == 2 && kw[0] == 'v' && kw[1] == 't') {
        double x[3];
        const size_t got = reals("vt", x, 1, 3, "u [v [w]]");
        ++count_[kvt];
        if (!check_) {
          c_.uv.push_back(float(x[0]));
          c_.uv.push_back(got >= 2 ? float(x[1]) : 0.0f);
          c_.skips.add("vt");  // taken back where a material has a map
        }
      } else if (std::string_view(kw, n) == "usemtl") {
        const char* b = skip_blanks(p_, end_);
        const char* e = argument_end(b, end_);
        if (!check_) c_.usemtl.push_back({c_.face_size.size(), std::string(b, e), line_});
        p_ = line_end(e, end_);
      } else if (std::string_view(kw, n) == "mtllib") {
        mtllib();
      } else if (n == 1 && kw[0] == 's') {
        smoothing_group();
      } else if (n == 1 && (kw[0] == 'o' || kw[0] == 'g')) {
        p_ = line_end(p_, end_);  // object and group names: ignored
      } else {
        if (!check_) c_.skips.add(std::string_view(kw, n));
        p_ = line_end(p_, end_);
      }
      // A statement read above ends at its line end (or a comment).
      p_ = skip_blanks(p_, end_);
      if (p_ < end_ && *p_ == '#') p_ = line_end(p_, end_);
      if (p_ < end_ && !is_eol(*p_)) trailing(kw, n);
      p_ = next_line(p_, end_);
    }
    c_.lines = line_;
    c_.vt = count_[kvt];
  }

 private:
  [[noreturn]] void fail(const char* at, std::string message) const {
    throw LocalError{line_, size_t(at - line_start_) + 1, std::move(message)};
  }
  [[noreturn, gnu::noinline, gnu::cold]] void trailing(const char* kw, size_t n) const {
    fail(p_, fmt::format("unexpected {} after the `{}` statement", quote(p_, token_end(p_, end_)), std::string_view(kw, n)));
  }

  void face(const char* kw) {
    size_t corners = 0;
    for (;;) {
      p_ = skip_blanks(p_, end_);
      if (at_statement_end(p_, end_)) break;
      ++corners;
      const int64_t v = index(corners, kv);
      int64_t vn = 0;
      if (p_ < end_ && *p_ == '/') {
        ++p_;
        if (p_ < end_ && *p_ == '/') {
          ++p_;
          vn = index(corners, kvn);
        } else {
          const int64_t vt = index(corners, kvt);
          if (!check_) {
            while (c_.corner_vt.size() < c_.corner_v.size()) c_.corner_vt.push_back(none);
            store(vt, kvt, &c_.corner_vt);
          }
          if (p_ < end_ && *p_ == '/') {
            ++p_;
            vn = index(corners, kvn);
          }
        }
      }
      if (p_ < end_ && !is_token_end(*p_)) bad_corner(corners);
      if (!check_) {
        store(v, kv, &c_.corner_v);
        if (vn == 0)
          c_.corner_vn.push_back(none);
        else
          store(vn, kvn, &c_.corner_vn);
      }
    }
    if (corners < 3) fail(kw, fmt::format("a face needs at least 3 corners; this one has {}", corners));
    if (!check_) c_.face_size.push_back(uint32_t(corners));
  }

  [[noreturn, gnu::noinline, gnu::cold]] void bad_corner(size_t corner) const {
    const char* t = p_;
    while (t > line_start_ && !is_blank(t[-1])) --t;
    fail(p_, fmt::format("face corner {}: unexpected {} in {} (corners are v, v/vt, v//vn or v/vt/vn)", corner,
                         quote(p_, p_ + 1), quote(t, token_end(t, end_))));
  }

  // One face-corner index at p_: [+-]digits, 1 to 2^32 - 1.
  int64_t index(size_t corner, Kind kind) {
    const char* const tok = p_;
    const char* q = p_;
    bool negative = false;
    if (q < end_ && (*q == '-' || *q == '+')) negative = *q++ == '-';
    const char* const digits = q;
    uint64_t value = 0;
    while (q < end_ && *q == '0') ++q;  // leading zeros: `000000000001` is 1, not 12 digits
    const char* const significant = q;
    while (q < end_ && static_cast<unsigned char>(*q - '0') < 10 && q - significant < 11)
      value = value * 10 + uint64_t(*q++ - '0');
    // No digits, zero, over 32 bits, or a fraction / exponent / 12th digit after them.
    if (q == digits || value - 1 >= 0xFFFFFFFFull ||
        (q < end_ && (*q == '.' || *q == 'e' || *q == 'E' || static_cast<unsigned char>(*q - '0') < 10)))
      bad_index(tok, corner, kind);
    p_ = q;
    const int64_t i = negative ? -int64_t(value) : int64_t(value);
    if (check_) check_range(tok, i, corner, kind);
    return i;
  }

  [[noreturn, gnu::noinline, gnu::cold]] void bad_index(const char* tok, size_t corner, Kind kind) const {
    const char* q = tok;
    if (q < end_ && (*q == '-' || *q == '+')) ++q;
    const char* const digits = q;
    uint64_t value = 0;
    bool over = false;
    for (; q < end_ && static_cast<unsigned char>(*q - '0') < 10; ++q) {
      value = value * 10 + uint64_t(*q - '0');
      over = over || value > 0xFFFFFFFFull;
      if (over) value = 0xFFFFFFFFFull;  // stays over, never wraps
    }
    const char* e = q;
    while (e < end_ && !is_token_end(*e) && *e != '/') ++e;
    const char* what = kind_name[kind];
    if (q == digits)
      fail(tok, fmt::format("face corner {}: {} index {} is not a number", corner, what,
                            tok == e ? std::string("(empty)") : quote(tok, e)));
    if (over) fail(tok, fmt::format("face corner {}: {} index {} does not fit in 32 bits", corner, what, quote(tok, q)));
    if (q < end_ && (*q == '.' || *q == 'e' || *q == 'E'))
      fail(tok, fmt::format("face corner {}: {} index {} is not a whole number", corner, what, quote(tok, e)));
    fail(tok, fmt::format("face corner {}: {} index 0 (OBJ indices start at 1)", corner, what));
  }

  void check_range(const char* tok, int64_t index, size_t corner, Kind kind) const {
    const uint64_t before = check_->prefix[kind] + count_[kind];
    const int64_t global = index < 0 ? int64_t(before) + index : index - 1;
    if (global >= 0 && uint64_t(global) < check_->total[kind]) return;
    if (index < 0)
      fail(tok, fmt::format("face corner {} refers to {} {} (relative) but only {} {} line{} precede it", corner,
                            kind_name[kind], index, before, kind_lines[kind], before == 1 ? "" : "s"));
    fail(tok, fmt::format("face corner {} refers to {} {} but the file has {} ({} lines)", corner, kind_name[kind],
                          index, check_->total[kind], kind_lines[kind]));
  }

  // Stores one index of a corner into `out`.
  void store(int64_t index, Kind kind, Span<uint32_t>* out) {
    if (index > 0) {
      c_.max_index[kind] = std::max(c_.max_index[kind], uint64_t(index));
      if (out) out->push_back(uint32_t(index - 1));
    } else {
      const int64_t target = int64_t(count_[kind]) + index;
      c_.min_target[kind] = std::min(c_.min_target[kind], target);
      if (out) {
        (kind == kv ? c_.relative_v : kind == kvn ? c_.relative_vn : c_.relative_vt)
            .push_back({uint32_t(out->size()), int32_t(std::max<int64_t>(target, INT32_MIN))});
        out->push_back(0);  // resolved after the prefix counts
      }
    }
  }

  // Reads at least `required`, at most `most` reals into `out`; returns how many.
  size_t reals(const char* what, double* out, size_t required, size_t most, const char* form) {
    size_t n = 0;
    for (;; ++n) {
      double value;
      const NumberResult r = read_real(p_, end_, value);
      if (r.status == NumberStatus::missing) break;
      if (n == most || r.status != NumberStatus::ok) bad_real(r, what, n, most, form);
      out[n] = value;
    }
    if (n < required) fail(p_, fmt::format("`{}` has {} value{}; {} expected", what, n, n == 1 ? "" : "s", form));
    return n;
  }
  [[noreturn, gnu::noinline, gnu::cold]] void bad_real(const NumberResult& r, const char* what, size_t n, size_t most,
                                                        const char* form) const {
    if (n == most) fail(r.begin, fmt::format("`{}` has more than {} values ({} expected)", what, most, form));
    fail(r.begin, fmt::format("`{}` value {} {}", what, n + 1, describe(r)));
  }

  void vertex(const char* kw) {
    double x[6];
    const size_t got = reals("v", x, 3, 6, "x y z, x y z w, or x y z r g b");
    if (got == 5) fail(p_, "`v` has 5 values; x y z, x y z w, or x y z r g b expected");
    for (int i = 0; i < 3; ++i)
      if (std::fabs(x[i]) > 1e37) fail(kw, fmt::format("`v` coordinate {} ({}) is out of float's range", i + 1, x[i]));
    if (got == 6) ++c_.colours;
    if (!check_) {
      if (count_[kv] == 0)
        for (int i = 0; i < 3; ++i) c_.lo[i] = c_.hi[i] = x[i];
      for (int i = 0; i < 3; ++i) {
        c_.lo[i] = std::min(c_.lo[i], x[i]);
        c_.hi[i] = std::max(c_.hi[i], x[i]);
        c_.v.push_back(x[i]);
      }
    }
    ++count_[kv];
  }

  // `s N` (N a whole number below 2^32; 0 is off) or `s off`.
  void smoothing_group() {
    const char* const b = skip_blanks(p_, end_);
    const char* const e = token_end(b, end_);
    const std::string_view token(b, size_t(e - b));
    uint64_t group = 0;
    bool ok = !token.empty() && token.size() <= 10;
    if (token != "off")
      for (char ch : token) {
        ok = ok && static_cast<unsigned char>(ch - '0') < 10;
        group = group * 10 + uint64_t(ch - '0');
      }
    if (!ok || group > 0xFFFFFFFFull) bad_smoothing(b, e);
    if (!check_) c_.smoothing.push_back({c_.face_size.size(), uint32_t(group)});
    p_ = e;
  }
  [[noreturn, gnu::noinline, gnu::cold]] void bad_smoothing(const char* b, const char* e) const {
    fail(b, fmt::format("`s` takes a smoothing group (a whole number below 2^32, 0 for off) or `off`; got {}",
                        b == e ? std::string("nothing") : quote(b, e)));
  }

  void mtllib() {
    // File names separated by blanks; `\ ` is a blank inside a name.
    Mtllib lib{{}, line_};
    std::string name;
    const char* q = skip_blanks(p_, end_);
    const char* const e = argument_end(q, end_);
    for (; q < e; ++q) {
      if (*q == '\\' && q + 1 < e && is_blank(q[1])) {
        name += *++q;
      } else if (is_blank(*q)) {
        if (!name.empty()) lib.names.push_back(std::move(name));
        name.clear();
      } else {
        name += *q;
      }
    }
    if (!name.empty()) lib.names.push_back(std::move(name));
    if (!check_) c_.mtllib.push_back(std::move(lib));
    p_ = e;
  }

  Chunk& c_;
  const Ranges* const check_;
  const char* p_;
  const char* const end_;
  const char* line_start_;
  size_t line_ = 0;
  uint64_t count_[3] = {0, 0, 0};  // chunk-local v, vn, vt so far
};

void parse_chunk(Chunk& c, const Ranges* check, ThreadStore* store) { ChunkParser(c, check, store).run(); }

std::string why_skipped(const std::string& kind) {
  for (const Skipped& s : skipped_kinds)
    if (kind == s.kind) return s.why;
  return "not an OBJ statement the reader knows";
}

// The index of texture file `t` in mesh.textures (each path once), after checking that
// it can be opened: a missing or unreadable file is an error naming the MTL and line,
// or, with MissingTextures::warn, no map (the constant alone) and a note in `missing`.
uint32_t texture_index(Mesh& mesh, const TextureFile& t, const ObjOptions& options, std::vector<std::string>& missing) {
  for (size_t i = 0; i < mesh.textures.size(); ++i)
    if (mesh.textures[i].path == t.path) return uint32_t(i);
  std::error_code ec;
  const bool regular = std::filesystem::is_regular_file(t.path, ec);
  const bool readable = regular && ::access(t.path.c_str(), R_OK) == 0;
  if (!readable) {
    const std::string what = fmt::format("{}:{}: `{}`: texture file \"{}\" {}", t.mtl, t.line, t.statement, t.path,
                                         !std::filesystem::exists(t.path, ec) ? "not found"
                                         : !regular                        ? "is not a regular file"
                                                                           : "cannot be read");
    if (options.missing_textures == MissingTextures::error)
      throw InputError(what + " (--missing-textures warn renders with the material's constant instead)");
    missing.push_back(what);
    return no_index;
  }
  mesh.textures.push_back(t);
  return uint32_t(mesh.textures.size() - 1);
}

// The text past a UTF-8 byte-order mark; UTF-16 is refused (it is not ASCII-compatible).
std::string_view without_byte_order_mark(std::string_view text, const std::string& file) {
  const auto byte = [&](size_t i) { return static_cast<unsigned char>(text[i]); };
  if (text.size() >= 2 && ((byte(0) == 0xFE && byte(1) == 0xFF) || (byte(0) == 0xFF && byte(1) == 0xFE)))
    throw InputError(fmt::format("{}: the file is UTF-16 encoded; OBJ files must be ASCII or UTF-8", file));
  if (text.size() >= 3 && byte(0) == 0xEF && byte(1) == 0xBB && byte(2) == 0xBF) text.remove_prefix(3);
  return text;
}

// Calls f(chunk index, the file line of the chunk's first line) for each chunk in file order.
template <class F>
void for_each_chunk(const std::vector<Chunk>& chunks, F&& f) {
  size_t first_line = 1;
  for (size_t i = 0; i < chunks.size(); ++i) {
    f(i, first_line);
    first_line += chunks[i].lines;
  }
}

// 1. The text cut at line ends into chunks of about `chunk_bytes` (the last line of a
// chunk is whole), parsed in parallel; the first failed chunk in file order names the error.
std::vector<Chunk> parse_chunks(std::string_view text, size_t chunk_bytes, tbb::task_arena& arena,
                                tbb::enumerable_thread_specific<ThreadStore>& stores, const ChunkDone& chunk_done,
                                const std::string& file) {
  std::vector<Chunk> chunks;
  const char* const end = text.data() + text.size();
  for (const char* b = text.data(); b < end;) {
    const char* e = b + std::min(chunk_bytes, size_t(end - b));
    while (e < end && e[-1] != '\n') ++e;
    Chunk c;
    c.begin = b;
    c.end = e;
    c.file_bytes = text.size();
    chunks.push_back(std::move(c));
    b = e;
  }
  arena.execute([&] {
    tbb::parallel_for(size_t(0), chunks.size(), [&](size_t i) {
      Chunk& c = chunks[i];
      try {
        parse_chunk(c, nullptr, &stores.local());
      } catch (LocalError& e) {
        c.failed = true;
        c.error = std::move(e);
      }
      if (chunk_done) chunk_done(c.begin, c.end);
    });
  });
  for_each_chunk(chunks, [&](size_t i, size_t first_line) {
    const Chunk& c = chunks[i];
    if (c.failed)
      throw InputError(fmt::format("{}:{}:{}: {}", file, first_line + c.error.line - 1, c.error.column, c.error.message));
  });
  return chunks;
}

// 2a. Every chunk's global `v`/`vn`/`vt` offsets (prefix counts) and the file's totals.
std::vector<Ranges> prefix_counts(const std::vector<Chunk>& chunks, const std::string& file) {
  std::vector<Ranges> ranges(chunks.size());
  uint64_t total[3] = {0, 0, 0};
  for (size_t i = 0; i < chunks.size(); ++i) {
    const uint64_t local[3] = {chunks[i].v.size() / 3, chunks[i].vn.size() / 3, chunks[i].vt};
    for (int k = 0; k < 3; ++k) {
      ranges[i].prefix[k] = total[k];
      total[k] += local[k];
    }
  }
  for (int k = 0; k < 3; ++k)
    if (total[k] > uint64_t(INT32_MAX))
      throw InputError(fmt::format("{}: more than {} {} lines", file, INT32_MAX, kind_lines[k]));
  for (Ranges& r : ranges) std::copy(total, total + 3, r.total);
  return ranges;
}

// 2b. Every index checked against the totals; the first chunk with a bad one is parsed
// again, sequentially, with its ranges, to name the line and column.
void check_index_ranges(const std::vector<Chunk>& chunks, const std::vector<Ranges>& ranges, const std::string& file) {
  for_each_chunk(chunks, [&](size_t i, size_t first_line) {
    const Chunk& c = chunks[i];
    bool bad = false;
    for (int k = 0; k < 3; ++k)
      bad = bad || c.max_index[k] > ranges[i].total[k] || int64_t(ranges[i].prefix[k]) + c.min_target[k] < 0;
    if (!bad) return;
    Chunk again;
    again.begin = c.begin;
    again.end = c.end;
    try {
      parse_chunk(again, &ranges[i], nullptr);
    } catch (LocalError& e) {
      throw InputError(fmt::format("{}:{}:{}: {}", file, first_line + e.line - 1, e.column, e.message));
    }
    throw InputError(fmt::format("{}: an index is out of range", file));  // not reached
  });
}

// 2c. Relative (negative) indices made global, in parallel; their lists freed.
void resolve_relative_indices(std::vector<Chunk>& chunks, const std::vector<Ranges>& ranges, tbb::task_arena& arena) {
  arena.execute([&] {
    tbb::parallel_for(size_t(0), chunks.size(), [&](size_t i) {
      Chunk& c = chunks[i];
      const auto resolve = [&](std::vector<Relative>& relative, Span<uint32_t>& corners, Kind kind) {
        for (const Relative& r : relative) corners[r.slot] = uint32_t(int64_t(ranges[i].prefix[kind]) + r.target);
        std::vector<Relative>().swap(relative);
      };
      resolve(c.relative_v, c.corner_v, kv);
      resolve(c.relative_vn, c.corner_vn, kvn);
      resolve(c.relative_vt, c.corner_vt, kvt);
    });
  });
}

// 2d. The materials of every MTL an `mtllib` names (each file once), in file order, their
// texture files checked (texture_index).
std::vector<NamedMaterial> load_material_libraries(const std::vector<Chunk>& chunks, const std::string& file,
                                                   const MtlLookup& mtl, const ObjOptions& options, Mesh& mesh) {
  std::vector<NamedMaterial> named;
  std::vector<std::string> missing;  // texture files not found, under MissingTextures::warn
  std::unordered_set<std::string> loaded;
  for_each_chunk(chunks, [&](size_t i, size_t first_line) {
    for (const Mtllib& lib : chunks[i].mtllib) {
      const size_t line = first_line + lib.line - 1;
      if (lib.names.empty()) mesh.warnings.push_back(fmt::format("{}:{}: `mtllib` names no file", file, line));
      for (const std::string& name : lib.names) {
        if (!loaded.insert(name).second) continue;
        const std::optional<MtlText> m = mtl ? mtl(name) : std::nullopt;
        if (!m) {
          mesh.warnings.push_back(fmt::format(
              "{}:{}: material library \"{}\" not found; its materials get the default material", file, line, name));
          continue;
        }
        std::vector<NamedMaterial> more;
        std::vector<TextureFile> files;
        try {
          more = parse_mtl(m->text, m->file, mesh.warnings, files);
        } catch (const InputError& e) {
          // The OBJ first (the line that names the MTL), then the MTL's own file:line.
          throw InputError(fmt::format("{}:{}: in the material library it names: {}", file, line, e.what()));
        }
        for (NamedMaterial& nm : more) {
          for (TextureMap* map : {&nm.maps.ka, &nm.maps.kd, &nm.maps.ks})
            if (map->present()) map->texture = texture_index(mesh, files[map->texture], options, missing);
          named.push_back(std::move(nm));
        }
      }
    }
  });
  if (!missing.empty())
    mesh.warnings.push_back(fmt::format(
        "{}{}; {} rendered with the material's constant alone (--missing-textures warn)", missing[0],
        missing.size() > 1 ? fmt::format(" (and {} more texture files)", missing.size() - 1) : "",
        missing.size() > 1 ? "their maps are" : "its map is"));
  return named;
}

// 2e. Each `usemtl` event's material id, per chunk, in file order (so the warnings come
// in file order): the first material of a name (hashed: 100k `usemtl` of 100k materials
// searched the list each time, 45 s); an undefined name gets `default_id`, and all
// undefined names make one warning with their count.
std::vector<std::vector<uint32_t>> resolve_usemtl(const std::vector<Chunk>& chunks,
                                                  const std::vector<NamedMaterial>& named, uint32_t default_id,
                                                  const std::string& file, std::vector<std::string>& warnings) {
  std::unordered_map<std::string, uint32_t> material_of_name;
  for (size_t i = 0; i < named.size(); ++i) material_of_name.try_emplace(named[i].name, uint32_t(i));
  std::unordered_set<std::string> unknown;
  std::string first_unknown;
  size_t first_unknown_line = 0;
  std::vector<std::vector<uint32_t>> event_material(chunks.size());
  for_each_chunk(chunks, [&](size_t i, size_t first_line) {
    for (const Usemtl& u : chunks[i].usemtl) {
      const auto it = material_of_name.find(u.name);
      event_material[i].push_back(it != material_of_name.end() ? it->second : default_id);
      if (it == material_of_name.end() && unknown.insert(u.name).second && unknown.size() == 1)
        first_unknown = u.name, first_unknown_line = first_line + u.line - 1;
    }
  });
  if (unknown.size() == 1)
    warnings.push_back(fmt::format(
        "{}:{}: material \"{}\" is not defined by any MTL file; its faces get the default material", file,
        first_unknown_line, unquoted(first_unknown)));
  else if (unknown.size() > 1)
    warnings.push_back(fmt::format("{}:{}: {} material names are not defined by any MTL file (the first: \"{}\"); "
                                   "their faces get the default material",
                                   file, first_unknown_line, unknown.size(), unquoted(first_unknown)));
  return event_material;
}

// 2f. One warning per kind of skipped statement, in order of first appearance (the first
// 32 kinds named, the rest lumped), and one for ignored vertex colours. `vt` is not
// skipped where a material has a map.
void warn_skipped(std::vector<Chunk>& chunks, bool any_maps, const std::string& file,
                  std::vector<std::string>& warnings) {
  SkipCounts skips;
  uint64_t colours = 0;
  for (Chunk& c : chunks) {
    colours += c.colours;
    for (const SkipCount& s : c.skips.list)
      if (!(any_maps && s.kind == "vt")) skips.add(s.kind, s.count);
    c.skips = SkipCounts{};
  }
  constexpr size_t named_kinds = 32;
  size_t others = 0;
  for (size_t i = named_kinds; i < skips.list.size(); ++i) others += skips.list[i].count;
  for (size_t i = 0; i < std::min(named_kinds, skips.list.size()); ++i) {
    const SkipCount& s = skips.list[i];
    const char* const plural = s.count == 1 ? "" : "s";
    if (s.kind.empty())  // not shown: it may be any text (atomic: a file named by mistake)
      warnings.push_back(fmt::format("{}: skipped {} line{} that start with no OBJ keyword", file, s.count, plural));
    else
      warnings.push_back(
          fmt::format("{}: skipped {} `{}` statement{} ({})", file, s.count, s.kind, plural, why_skipped(s.kind)));
  }
  if (others > 0)
    warnings.push_back(fmt::format("{}: skipped {} more statement{} of {} other unknown kinds", file, others,
                                   others == 1 ? "" : "s", skips.list.size() - named_kinds));
  if (colours > 0)
    warnings.push_back(fmt::format(
        "{}: ignored the r g b vertex colours of {} `v` line{} (colours come from the material)", file, colours,
        colours == 1 ? "" : "s"));
}

// The file's coordinates, made once the chunks are parsed (phase 3).
struct Coordinates {
  ThpBuffer<Vec3> position, normal;  // positions relative to Mesh::offset; unit `vn` (zero: none)
  ThpBuffer<TexCoord> coord;         // only where a material has a map
};

// 3. The bounding-box centre (min and max are exact, so the merge order cannot change
// them) as Mesh::offset, positions relative to it in float, unit normals, (u, v) where
// `keep_coords`; computed per chunk in parallel.
void make_coordinates(const std::vector<Chunk>& chunks, const std::vector<Ranges>& ranges, bool keep_coords,
                      bool big, tbb::task_arena& arena, Mesh& mesh, Coordinates& out) {
  const uint64_t* const total = ranges.empty() ? nullptr : ranges[0].total;
  const size_t nv = total ? size_t(total[kv]) : 0, nn = total ? size_t(total[kvn]) : 0;
  const size_t nt = total && keep_coords ? size_t(total[kvt]) : 0;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  bool any = false;
  for (const Chunk& c : chunks) {
    if (c.v.empty()) continue;
    for (int k = 0; k < 3; ++k) {
      lo[k] = any ? std::min(lo[k], c.lo[k]) : c.lo[k];
      hi[k] = any ? std::max(hi[k], c.hi[k]) : c.hi[k];
    }
    any = true;
  }
  mesh.offset = {(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
  const double centre[3] = {mesh.offset.x, mesh.offset.y, mesh.offset.z};
  mesh.position_count = uint32_t(nv);
  out.position.use_huge_pages(big);
  out.normal.use_huge_pages(big);
  out.position.resize_for_overwrite(nv);
  out.normal.resize_for_overwrite(nn);
  out.coord.resize_for_overwrite(nt);
  arena.execute([&] {
    tbb::parallel_for(size_t(0), chunks.size(), [&](size_t i) {
      const Chunk& c = chunks[i];
      Vec3* pos = out.position.data() + ranges[i].prefix[kv];
      for (size_t j = 0; j < c.v.size() / 3; ++j)
        pos[j] = {float(c.v[3 * j] - centre[0]), float(c.v[3 * j + 1] - centre[1]), float(c.v[3 * j + 2] - centre[2])};
      Vec3* nrm = out.normal.data() + ranges[i].prefix[kvn];
      // A `vn` of zero or non-finite length is "no normal": the averaged one is used.
      for (size_t j = 0; j < c.vn.size() / 3; ++j)
        nrm[j] = normalize_or(Vec3{c.vn[3 * j], c.vn[3 * j + 1], c.vn[3 * j + 2]}, Vec3{0, 0, 0});
      if (nt == 0) return;
      TexCoord* uv = out.coord.data() + ranges[i].prefix[kvt];
      for (size_t j = 0; j < c.uv.size() / 2; ++j) uv[j] = {c.uv[2 * j], c.uv[2 * j + 1]};
    });
  });
}

// The mesh's vertices, made from face corners in first-seen order (phase 4). A vertex is
// a distinct (v, vn, material) triple, as in an OpenGL vertex buffer drawn per material:
// Gouraud's vertex intensity depends on the material, so a vertex on a material boundary
// is two vertices. With texture maps, a vertex of a textured material is a distinct (v,
// vn, vt, material): its texture coordinate is the corner's. Found through a chain per
// OBJ position: first_of[v] is the first vertex made from position v, next_of[i] the
// next vertex with vertex i's position. A chain holds its first `chain_most` vertices;
// the rest are hashed (300k faces sharing vertex 1, each with its own `vn`, walked a
// 300k chain: 107 s).
class CornerVertices {
 public:
  CornerVertices(const Coordinates& coordinates, size_t positions, bool big, Mesh& mesh)
      : coordinates_(coordinates), keep_coords_(coordinates.coord.size() > 0), mesh_(mesh) {
    for (ThpBuffer<uint32_t>* b : {&first_of_, &next_of_, &normal_of_, &material_of_, &coord_of_})
      b->use_huge_pages(big);
    first_of_.resize_for_overwrite(positions);
    std::fill(first_of_.data(), first_of_.data() + positions, none);
    mesh.positions.reserve(positions);
    mesh.normals.reserve(positions);
    mesh.position_id.reserve(positions);
    advise_huge(mesh.positions.data(), positions * sizeof(Vec3));
    advise_huge(mesh.normals.data(), positions * sizeof(Vec3));
    advise_huge(mesh.position_id.data(), positions * sizeof(uint32_t));
  }

  // The vertex of corner (v, vn, vt) of a face of `material`; vt is `none` where the
  // material has no map (the corner is not split by it).
  uint32_t operator()(uint32_t v, uint32_t vn, uint32_t material, uint32_t vt) {
    if (!keep_coords_) vt = none;
    uint32_t* link = &first_of_[v];
    size_t walked = 0;
    for (; *link != none && walked < chain_most; link = &next_of_[*link], ++walked)
      if (normal_of_[*link] == vn && material_of_[*link] == material && coord_of(*link) == vt) return *link;
    const uint32_t id = uint32_t(mesh_.positions.size());
    if (walked < chain_most)
      *link = id;
    else if (const auto [it, fresh] = overflow_.try_emplace(CornerKey{v, vn, material, vt}, id); !fresh)
      return it->second;
    next_of_.push_back(none);
    normal_of_.push_back(vn);
    material_of_.push_back(material);
    mesh_.positions.push_back(coordinates_.position[v]);
    mesh_.normals.push_back(vn != none ? coordinates_.normal[vn] : Vec3{0, 0, 0});
    mesh_.position_id.push_back(v);
    if (keep_coords_) {
      coord_of_.push_back(vt);
      mesh_.uvs.push_back(vt != none ? coordinates_.coord[vt] : TexCoord{});
    }
    return id;
  }

 private:
  static constexpr size_t chain_most = 16;
  struct CornerKey {
    uint32_t v, vn, material, vt;
    bool operator==(const CornerKey&) const = default;
  };
  struct CornerHash {
    size_t operator()(const CornerKey& k) const {
      return size_t(((uint64_t(k.v) << 32 | k.vn) ^ (uint64_t(k.material) << 16) ^ (uint64_t(k.vt) << 40)) *
                        0x9E3779B97F4A7C15ull >>
                    7);
    }
  };
  uint32_t coord_of(uint32_t vertex) const { return keep_coords_ ? coord_of_[vertex] : none; }

  const Coordinates& coordinates_;
  const bool keep_coords_;
  Mesh& mesh_;
  ThpBuffer<uint32_t> first_of_, next_of_, normal_of_, material_of_, coord_of_;
  std::unordered_map<CornerKey, uint32_t, CornerHash> overflow_;
};

// The faces' sizes over the whole file.
struct FaceTotals {
  size_t triangles = 0, faces = 0, corners = 0;
};
FaceTotals face_totals(const std::vector<Chunk>& chunks) {
  FaceTotals t;
  for (const Chunk& c : chunks) {
    for (uint32_t s : c.face_size) t.triangles += s - 2, t.corners += s;
    t.faces += c.face_size.size();
  }
  return t;
}

// One face's triangles appended to the mesh, and its polygon where the mesh keeps them
// (faces of more than three corners are kept as polygons, mesh.h, MeshPolygons; a mesh of
// triangles keeps none).
void add_face(const std::vector<uint32_t>& corners, uint32_t material, bool keep_polygons, Mesh& mesh) {
  const size_t before = mesh.triangles.size();
  if (corners.size() == 3)  // the common case, as triangulate() does it
    mesh.triangles.push_back({{corners[0], corners[1], corners[2]}});
  else
    triangulate(corners, mesh.positions, mesh.triangles);
  // triangulate() cuts an n-gon into n - 2 triangles (fewer for a huge face that repeats its corners).
  const size_t made = mesh.triangles.size() - before;
  mesh.material_ids.insert(mesh.material_ids.end(), made, material);
  if (!keep_polygons) return;
  MeshPolygons& polygons = mesh.polygons;
  polygons.face_of.insert(polygons.face_of.end(), made, uint32_t(polygons.corner_start.size()));
  polygons.corner_start.push_back(uint32_t(polygons.corners.size()));
  polygons.corners.insert(polygons.corners.end(), corners.begin(), corners.end());
}

// 4. Vertices and triangles, in file order: each face's material and smoothing group
// from the events before it, its corners as vertices (CornerVertices), its triangles
// (add_face). Returns whether some face has the default material.
bool build_faces(const std::vector<Chunk>& chunks, const std::vector<std::vector<uint32_t>>& event_material,
                 uint32_t default_id, CornerVertices& vertex, Mesh& mesh) {
  const FaceTotals totals = face_totals(chunks);
  const bool keep_polygons = totals.triangles != totals.faces;
  if (keep_polygons) {
    mesh.polygons.face_of.reserve(totals.triangles);
    mesh.polygons.corner_start.reserve(totals.faces + 1);
    mesh.polygons.corners.reserve(totals.corners);
  }
  mesh.triangles.reserve(totals.triangles);
  mesh.material_ids.reserve(totals.triangles);
  advise_huge(mesh.triangles.data(), totals.triangles * sizeof(Triangle));
  advise_huge(mesh.material_ids.data(), totals.triangles * sizeof(uint32_t));
  const auto textured = [&](uint32_t m) { return m < mesh.material_maps.size() && mesh.material_maps[m].any(); };
  // Smoothing groups, per OBJ face, where some `s` line exists; faces before the first
  // are off (0), as the OBJ format's default.
  const bool smoothing = std::any_of(chunks.begin(), chunks.end(), [](const Chunk& c) { return !c.smoothing.empty(); });
  if (smoothing) mesh.face_groups.reserve(totals.faces);
  uint32_t material = default_id, group = 0;
  bool uses_default = false;
  std::vector<uint32_t> corners;
  for (size_t i = 0; i < chunks.size(); ++i) {
    const Chunk& c = chunks[i];
    size_t corner = 0, event = 0, s_event = 0;
    for (size_t f = 0; f < c.face_size.size(); ++f) {
      while (event < c.usemtl.size() && c.usemtl[event].face <= f) material = event_material[i][event++];
      while (s_event < c.smoothing.size() && c.smoothing[s_event].face <= f) group = c.smoothing[s_event++].group;
      if (smoothing) mesh.face_groups.push_back(group);
      uses_default = uses_default || material == default_id;
      const bool with_vt = textured(material);
      corners.clear();
      for (size_t k = 0; k < c.face_size[f]; ++k, ++corner) {
        const uint32_t vt = with_vt && corner < c.corner_vt.size() ? c.corner_vt[corner] : none;
        corners.push_back(vertex(c.corner_v[corner], c.corner_vn[corner], material, vt));
      }
      add_face(corners, material, keep_polygons, mesh);
    }
    // The events after the chunk's last face still set the material of the next chunk.
    while (event < c.usemtl.size()) material = event_material[i][event++];
    while (s_event < c.smoothing.size()) group = c.smoothing[s_event++].group;
  }
  if (keep_polygons) mesh.polygons.corner_start.push_back(uint32_t(mesh.polygons.corners.size()));
  return uses_default;
}

// The materials as the mesh holds them (texture maps only where some material has one),
// and the id of the default material that faces without a defined one get.
uint32_t add_materials(const std::vector<NamedMaterial>& named, Mesh& mesh) {
  const bool any_maps = std::any_of(named.begin(), named.end(), [](const NamedMaterial& nm) { return nm.maps.any(); });
  for (const NamedMaterial& nm : named) {
    mesh.materials.push_back(nm.material);
    if (any_maps) mesh.material_maps.push_back(nm.maps);
  }
  return uint32_t(mesh.materials.size());
}

// The bytes each parse task takes: the asked size (at most 1 GiB), or enough chunks for
// eight per thread, between 64 KiB and 4 MiB.
size_t chunk_size(size_t text_bytes, size_t concurrency, size_t asked) {
  if (asked > 0) return std::min(asked, size_t(1) << 30);
  return std::clamp<size_t>(text_bytes / (8 * concurrency), size_t(1) << 16, size_t(1) << 22);
}

}  // namespace

Mesh read_obj(std::string_view text, const std::string& file, const MtlLookup& mtl, const ObjOptions& options,
              const ChunkDone& chunk_done) {
  using clock = std::chrono::steady_clock;
  const auto since = [](clock::time_point t) { return std::chrono::duration<double>(clock::now() - t).count(); };
  auto t0 = clock::now();
  text = without_byte_order_mark(text, file);
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  const size_t concurrency = size_t(std::max(1, arena.max_concurrency()));
  tbb::enumerable_thread_specific<ThreadStore> stores;
  std::vector<Chunk> chunks = parse_chunks(text, chunk_size(text.size(), concurrency, options.chunk_bytes), arena,
                                           stores, chunk_done, file);
  if (options.times) *options.times = {since(t0), 0, 0, text.size(), chunks.size()};
  t0 = clock::now();

  const std::vector<Ranges> ranges = prefix_counts(chunks, file);
  check_index_ranges(chunks, ranges, file);
  resolve_relative_indices(chunks, ranges, arena);
  Mesh mesh;
  mesh.source = file;
  const std::vector<NamedMaterial> named = load_material_libraries(chunks, file, mtl, options, mesh);
  const uint32_t default_id = add_materials(named, mesh);
  const auto event_material = resolve_usemtl(chunks, named, default_id, file, mesh.warnings);
  const bool any_maps = !mesh.material_maps.empty();
  warn_skipped(chunks, any_maps, file, mesh.warnings);

  const bool big = text.size() >= (size_t(8) << 20);
  Coordinates coordinates;
  make_coordinates(chunks, ranges, any_maps, big, arena, mesh, coordinates);
  for (ThreadStore& st : stores) {
    st.v.release();
    st.vn.release();
    st.vt.release();
  }
  if (options.times) options.times->resolve = since(t0);
  t0 = clock::now();

  CornerVertices vertex(coordinates, mesh.position_count, big, mesh);
  const bool uses_default = build_faces(chunks, event_material, default_id, vertex, mesh);
  stores.clear();
  if (mesh.triangles.empty())
    throw InputError(fmt::format("{}: the mesh has no triangles (no `f` lines with 3 or more vertices)", file));
  if (uses_default) mesh.materials.push_back(Material{});
  if (uses_default && !mesh.material_maps.empty()) mesh.material_maps.push_back(MaterialMaps{});
  if (options.times) options.times->build = since(t0);
  return mesh;
}

}  // namespace shadecast
