// SPDX-License-Identifier: Apache-2.0
#include "scene/mtl_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <unordered_set>
#include <utility>

#include <fmt/format.h>

#include "shadecast/base/error.h"
#include "scene/text_scan.h"

namespace shadecast {
namespace {

using namespace text;

// Statements of the MTL format (and common extensions) the renderer does not use.
struct Skipped {
  const char* kind;
  const char* why;
};
constexpr Skipped skipped_kinds[] = {
    {"map_Ns", "texture map"},    {"map_d", "texture map"},      {"map_Tr", "texture map"},
    {"map_bump", "texture map"},  {"map_Bump", "texture map"},   {"bump", "texture map"},
    {"disp", "texture map"},      {"decal", "texture map"},      {"refl", "texture map"},
    {"map_Ke", "texture map"},    {"map_Pr", "texture map"},     {"map_Pm", "texture map"},
    {"map_Ps", "texture map"},    {"norm", "texture map"},       {"map_refl", "texture map"},
    {"d", "dissolve (no transparency)"},  {"Tr", "transparency"},  {"Tf", "transmission filter"},
    {"Kt", "transmittance"},      {"illum", "illumination model (the spec's model is used)"},
    {"Ni", "refraction index"},   {"Ke", "emission"},            {"sharpness", "reflection sharpness"},
    {"Pr", "PBR roughness"},      {"Pm", "PBR metallic"},        {"Ps", "PBR sheen"},
    {"Pc", "PBR clearcoat"},      {"Pcr", "PBR clearcoat roughness"},  {"aniso", "PBR anisotropy"},
    {"anisor", "PBR anisotropy rotation"},
};

struct SkipCount {
  std::string kind, why;
  size_t count;
};

// The options of a map statement (the MTL standard) and how many numbers each takes;
// only -clamp, -o and -s change the lookup.
struct MapOption {
  const char* name;
  size_t least, most;  // numbers (0, 0: one on/off or word argument)
  bool used;
};
constexpr MapOption map_options[] = {
    {"-clamp", 0, 0, true}, {"-o", 1, 3, true},       {"-s", 1, 3, true},      {"-t", 1, 3, false},
    {"-blendu", 0, 0, false}, {"-blendv", 0, 0, false}, {"-cc", 0, 0, false},  {"-bm", 1, 1, false},
    {"-boost", 1, 1, false},  {"-mm", 2, 2, false},     {"-texres", 1, 1, false}, {"-imfchan", 0, 0, false},
    {"-type", 0, 0, false},
};

// Reads `map_K? [options] name` from p (after the keyword) to the line end.
class MapStatement {
 public:
  MapStatement(const char* p, const char* end, const std::function<void(const char*, const std::string&)>& fail)
      : p_(p), end_(line_end(p, end)), fail_(fail) {}

  // The map's options into `map`, its file name returned; unused options named in `unused`.
  std::string read(std::string_view key, TextureMap& map, std::vector<std::string>& unused) {
    for (;;) {
      p_ = skip_blanks(p_, end_);
      if (p_ >= end_ || *p_ != '-') break;
      const char* const t = p_;
      const std::string_view opt(t, size_t(token_end(t, end_) - t));
      const MapOption* o = nullptr;
      for (const MapOption& m : map_options)
        if (opt == m.name) o = &m;
      if (!o) break;  // a file name that starts with '-'
      p_ = token_end(t, end_);
      if (o->most == 0) {
        const char* a = skip_blanks(p_, end_);
        const std::string_view arg(a, size_t(token_end(a, end_) - a));
        if (arg.empty()) fail_(a, fmt::format("`{}` option {} needs a value", key, opt));
        if (opt == "-clamp") {
          if (arg != "on" && arg != "off") fail_(a, fmt::format("`{} -clamp` takes on or off, not {}", key, quote(a, a + arg.size())));
          map.clamp = arg == "on";
        }
        p_ = a + arg.size();
      } else {
        double v[3] = {0, 0, 0};
        size_t n = 0;
        for (; n < o->most; ++n) {
          const char* const before = p_;
          const NumberResult r = read_real(p_, end_, v[n]);
          if (r.status == NumberStatus::missing || (r.status != NumberStatus::ok && n >= o->least)) {
            p_ = before;
            break;
          }
          if (r.status != NumberStatus::ok) fail_(r.begin, fmt::format("`{} {}` value {} {}", key, opt, n + 1, describe(r)));
        }
        if (n < o->least) fail_(p_, fmt::format("`{} {}` needs {} number{}", key, opt, o->least, o->least == 1 ? "" : "s"));
        for (size_t i = 0; i < n; ++i)
          if (!std::isfinite(float(v[i]))) fail_(t, fmt::format("`{} {}` value {} is out of float's range", key, opt, i + 1));
        const auto too_far = [](double x) { return !(std::fabs(float(x)) <= max_texture_coordinate); };
        if ((opt == "-o" || opt == "-s") && std::any_of(v, v + n, too_far))
          fail_(t, fmt::format("`{} {}` values are limited to {:g} in magnitude (so a lookup stays inside float)", key,
                               opt, max_texture_coordinate));
        if (opt == "-o" || opt == "-s") {
          float* out = opt == "-o" ? map.offset : map.scale;
          out[0] = float(v[0]);
          if (n >= 2) out[1] = float(v[1]);
        }
      }
      if (!o->used) unused.emplace_back(opt);
    }
    const char* b = skip_blanks(p_, end_);
    const char* e = end_;
    while (e > b && is_blank(e[-1])) --e;
    if (e - b >= 2 && ((*b == '"' && e[-1] == '"') || (*b == '\'' && e[-1] == '\''))) ++b, --e;
    if (b == e) fail_(b, fmt::format("`{}` names no texture file", key));
    return std::string(b, e);
  }
  const char* end() const { return end_; }

 private:
  const char* p_;
  const char* const end_;
  const std::function<void(const char*, const std::string&)>& fail_;
};

// One MTL file, statement by statement (parse_mtl): the materials, their maps and
// texture files, and what the warnings say once the file is read.
class MtlParser {
 public:
  MtlParser(std::string_view text, const std::string& file, std::vector<TextureFile>& textures)
      : file_(file), textures_(textures), p_(text.data()), end_(text.data() + text.size()) {
    const auto byte = [&](size_t i) { return static_cast<unsigned char>(text[i]); };
    if (text.size() >= 3 && byte(0) == 0xEF && byte(1) == 0xBB && byte(2) == 0xBF) p_ += 3;
    if (size_t(end_ - p_) >= 2 && ((static_cast<unsigned char>(p_[0]) == 0xFE && static_cast<unsigned char>(p_[1]) == 0xFF) ||
                                   (static_cast<unsigned char>(p_[0]) == 0xFF && static_cast<unsigned char>(p_[1]) == 0xFE)))
      throw InputError(fmt::format("{}: the file is UTF-16 encoded; MTL files must be ASCII or UTF-8", file));
  }

  std::vector<NamedMaterial> run(std::vector<std::string>& warnings) {
    while (p_ < end_) {
      ++line_;
      line_start_ = p_;
      const std::string_view key = keyword_at(p_, end_);
      statement(key.data(), key);
      p_ = next_line(p_, end_);
    }
    add_warnings(warnings);
    return std::move(out_);
  }

 private:
  void statement(const char* kw, std::string_view key) {
    if (key.empty() || key[0] == '#') {
      p_ = line_end(p_, end_);
      return;
    }
    if (key == "newmtl") return newmtl();
    if (key == "Ka" || key == "Kd" || key == "Ks" || key == "Ns") return coefficient(kw, key);
    if (key == "map_Ka" || key == "map_Kd" || key == "map_Ks") return texture_map(kw, key);
    skipped(key);
  }

  void newmtl() {
    ++statements_;
    const char* b = skip_blanks(p_, end_);
    const char* e = argument_end(b, end_);
    std::string name(b, e);
    // A name defined again is dropped (the first wins, as in tinyobjloader), and said.
    if (!names_.insert(name).second && duplicates_++ == 0) first_duplicate_ = name, first_duplicate_line_ = line_;
    out_.push_back({std::move(name), Material{}, MaterialMaps{}, line_});
    Material& m = out_.back().material;
    m.ka = m.kd = m.ks = Rgb{0, 0, 0};
    m.ns = 1;
    has_kd_ = false;
    p_ = line_end(e, end_);
  }

  // `Ka`/`Kd`/`Ks` r g b (or one grey value) and `Ns` n: finite and >= 0.
  void coefficient(const char* kw, std::string_view key) {
    ++statements_;
    if (out_.empty()) fail(kw, fmt::format("`{}` before any `newmtl`", key));
    const char* const values = skip_blanks(p_, end_);
    const std::string_view first(values, size_t(token_end(values, end_) - values));
    if (key != "Ns" && (first == "spectral" || first == "xyz"))
      fail(values, fmt::format("`{} {}` colours are not supported (give r g b)", key, first));
    const size_t wanted = key == "Ns" ? 1 : 3;
    double c[3] = {0, 0, 0};
    const size_t n = read_values(key, wanted, c);
    if (n == 1) c[1] = c[2] = c[0];
    NamedMaterial& nm = out_.back();
    for (size_t i = 0; i < wanted; ++i)
      if (!(c[i] >= 0) || !std::isfinite(float(c[i])))
        fail(values, fmt::format("material \"{}\": {} must be finite and >= 0 (got {})", nm.name, key, c[i]));
    if (key == "Ns") {
      nm.material.ns = float(c[0]);
      ns_line_.resize(out_.size());
      ns_line_.back() = line_;
    } else {
      (key == "Ka" ? nm.material.ka : key == "Kd" ? nm.material.kd : nm.material.ks) =
          Rgb{float(c[0]), float(c[1]), float(c[2])};
      has_kd_ = has_kd_ || key == "Kd";
    }
    p_ = line_end(p_, end_);
  }

  // The numbers of a coefficient statement: 1 or `wanted`, nothing after them.
  size_t read_values(std::string_view key, size_t wanted, double* c) {
    size_t n = 0;
    for (; n < 3; ++n) {
      const NumberResult r = read_real(p_, end_, c[n]);
      if (r.status == NumberStatus::missing) break;
      if (r.status != NumberStatus::ok) fail(r.begin, fmt::format("`{}` value {} {}", key, n + 1, describe(r)));
      if (n + 1 > wanted)
        fail(r.begin, fmt::format("`{}` takes {} value{}", key, wanted, wanted == 1 ? "" : "s (r g b) or 1 (grey)"));
    }
    if (n == 0) fail(p_, fmt::format("`{}` needs {}", key, key == "Ns" ? "a value" : "r g b (or one grey value)"));
    if (n == 2) fail(p_, fmt::format("`{}` has 2 values; give r g b, or one value for grey", key));
    if (const char* t = skip_blanks(p_, end_); !at_statement_end(t, end_))
      fail(t, fmt::format("unexpected {} after the `{}` values", quote(t, token_end(t, end_)), key));
    return n;
  }

  void texture_map(const char* kw, std::string_view key) {
    ++statements_;
    if (out_.empty()) fail(kw, fmt::format("`{}` before any `newmtl`", key));
    // tinyobjloader's default: a diffuse map without a Kd makes Kd 0.6.
    if (key == "map_Kd" && !has_kd_) out_.back().material.kd = Rgb{0.6f, 0.6f, 0.6f};
    MaterialMaps& maps = out_.back().maps;
    TextureMap& map = key == "map_Ka" ? maps.ka : key == "map_Kd" ? maps.kd : maps.ks;
    // Given again: the last statement is the map (as tinyobjloader reads it), said once.
    if (map.present() && repeated_maps_++ == 0)
      first_repeated_map_ = fmt::format("{}:{}: material \"{}\" gives `{}` again (first at line {}); the last one is used",
                                        file_, line_, unquoted(out_.back().name), key, textures_[map.texture].line);
    map = TextureMap{};
    MapStatement statement(p_, end_, fail_);
    const std::string name = statement.read(key, map, unused_options_);
    map.texture = uint32_t(textures_.size());
    textures_.push_back({texture_path(file_, name), file_, line_, std::string(key)});
    p_ = statement.end();
  }

  // A statement the renderer does not use, counted by kind (the first 32 kinds); a line
  // that starts with no keyword is counted apart and never quoted (it may be any file's text).
  void skipped(std::string_view key) {
    std::string why = "unknown statement";
    for (const Skipped& s : skipped_kinds)
      if (key == s.kind) why = s.why, ++statements_;
    if (!is_keyword(key)) {
      ++not_statements_;
      p_ = line_end(p_, end_);
      return;
    }
    const std::string kind = key.size() > 24 ? std::string(key.substr(0, 24)) + "..." : std::string(key);
    const auto s = std::find_if(skips_.begin(), skips_.end(), [&](const SkipCount& c) { return c.kind == kind; });
    if (s != skips_.end()) ++s->count;
    else if (skips_.size() < 32) skips_.push_back({kind, why, 1});
    p_ = line_end(p_, end_);
  }

  void add_warnings(std::vector<std::string>& warnings) const {
    if (statements_ == 0 && (not_statements_ > 0 || !skips_.empty())) {
      // Nothing of the format in it (`mtllib /etc/passwd`): one warning, nothing quoted.
      warnings.push_back(fmt::format("{}: not a material library (no MTL statement in {} lines); its materials get "
                                     "the default material",
                                     file_, line_));
      return;
    }
    for (size_t i = 0; i < unused_options_.size(); ++i)
      if (std::find(unused_options_.begin(), unused_options_.begin() + std::ptrdiff_t(i), unused_options_[i]) ==
          unused_options_.begin() + std::ptrdiff_t(i))
        warnings.push_back(fmt::format("{}: texture map option {} read and not used (only -clamp, -o and -s change "
                                       "the lookup)", file_, unused_options_[i]));
    for (const SkipCount& s : skips_)
      warnings.push_back(fmt::format("{}: skipped {} `{}` statement{} ({}: not used by the renderer)", file_, s.count,
                                     s.kind, s.count == 1 ? "" : "s", s.why));
    if (not_statements_ > 0)
      warnings.push_back(fmt::format("{}: skipped {} line{} that start with no MTL keyword", file_, not_statements_,
                                     not_statements_ == 1 ? "" : "s"));
    blown_out_warning(warnings);
    if (repeated_maps_ > 0)
      warnings.push_back(first_repeated_map_ + (repeated_maps_ == 1 ? std::string()
                                                : fmt::format(" ({} such repeated map statements in all)", repeated_maps_)));
    if (duplicates_ > 0)
      warnings.push_back(fmt::format(
          "{}:{}: material \"{}\" is defined again{}; the first definition of a name is used, the later ones are "
          "ignored",
          file_, first_duplicate_line_, unquoted(first_duplicate_),
          duplicates_ == 1 ? std::string() : fmt::format(" ({} such repeated `newmtl` in all)", duplicates_)));
  }

  // `Ns 0` with `Ks` > 0 (what 3ds Max's exporter writes for "no highlight"): (V.R)^0 = 1
  // wherever the specular term is lit (docs/spec.md, "Powers at 0"), so ks is added in
  // full over the whole lit side. Said once per file, at the first such material's `Ns`.
  void blown_out_warning(std::vector<std::string>& warnings) const {
    size_t count = 0, first = 0;
    for (size_t i = 0; i < out_.size() && i < ns_line_.size(); ++i) {
      const Material& m = out_[i].material;
      if (m.ns != 0 || !(m.ks.r > 0 || m.ks.g > 0 || m.ks.b > 0)) continue;
      if (count++ == 0) first = i;
    }
    if (count == 0) return;
    warnings.push_back(fmt::format(
        "{}:{}: material \"{}\" has Ns 0 and Ks > 0{}: (V.R)^0 = 1, so the whole of Ks is added wherever a light "
        "reaches the surface (every lit mode looks blown out); give Ks 0 for no highlight, or an Ns such as 10",
        file_, ns_line_[first], unquoted(out_[first].name),
        count == 1 ? std::string() : fmt::format(" ({} such materials in all)", count)));
  }

  [[noreturn]] void fail(const char* at, const std::string& message) const {
    throw InputError(fmt::format("{}:{}:{}: {}", file_, line_, at - line_start_ + 1, message));
  }

  const std::string& file_;
  std::vector<TextureFile>& textures_;
  const char* p_;
  const char* const end_;
  const char* line_start_ = nullptr;
  size_t line_ = 0;
  // fail, for MapStatement.
  const std::function<void(const char*, const std::string&)> fail_ = [this](const char* at, const std::string& msg) {
    fail(at, msg);
  };
  std::vector<NamedMaterial> out_;
  std::vector<std::string> unused_options_;
  std::vector<SkipCount> skips_;
  bool has_kd_ = false;
  std::unordered_set<std::string> names_;
  std::vector<size_t> ns_line_;  // per material: the line of its `Ns` (0: none; a material without one has ns 1)
  size_t duplicates_ = 0, first_duplicate_line_ = 0;
  size_t repeated_maps_ = 0;
  std::string first_repeated_map_;  // the warning's text for the first one
  std::string first_duplicate_;
  size_t statements_ = 0, not_statements_ = 0;  // MTL statements, and lines that start with no keyword
};

}  // namespace

std::string texture_path(const std::string& mtl_file, const std::string& name) {
  std::string portable = name;
  for (char& c : portable)
    if (c == '\\') c = '/';
  const std::filesystem::path p(portable);
  if (p.is_absolute()) return p.lexically_normal().string();
  return (std::filesystem::path(mtl_file).parent_path() / p).lexically_normal().string();
}

std::vector<NamedMaterial> parse_mtl(std::string_view text, const std::string& file,
                                     std::vector<std::string>& warnings) {
  std::vector<TextureFile> textures;
  return parse_mtl(text, file, warnings, textures);
}

std::vector<NamedMaterial> parse_mtl(std::string_view text, const std::string& file,
                                     std::vector<std::string>& warnings, std::vector<TextureFile>& textures) {
  return MtlParser(text, file, textures).run(warnings);
}

}  // namespace shadecast
