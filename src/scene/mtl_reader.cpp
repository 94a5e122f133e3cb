#include "shadecast/scene/mtl_reader.h"

#include <cmath>
#include <unordered_set>
#include <utility>

#include <fmt/format.h>

#include "shadecast/base/error.h"
#include "shadecast/scene/text_scan.h"

namespace shadecast {
namespace {

using namespace text;

// Statements of the MTL format (and common extensions) the renderer does not use.
struct Skipped {
  const char* kind;
  const char* why;
};
constexpr Skipped skipped_kinds[] = {
    {"map_Ka", "texture map"},    {"map_Kd", "texture map"},     {"map_Ks", "texture map"},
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

std::string unquoted(const std::string& s) {
  const std::string q = quote(s.data(), s.data() + s.size());
  return q.substr(1, q.size() - 2);
}

struct SkipCount {
  std::string kind, why;
  size_t count;
};

}  // namespace

std::vector<NamedMaterial> parse_mtl(std::string_view text, const std::string& file,
                                     std::vector<std::string>& warnings) {
  std::vector<NamedMaterial> out;
  std::vector<SkipCount> skips;
  bool has_kd = false;
  // A name defined again is dropped (the first wins, as in tinyobjloader), and said.
  std::unordered_set<std::string> names;
  size_t duplicates = 0, first_duplicate_line = 0;
  std::string first_duplicate;
  size_t statements = 0, not_statements = 0;  // lines that are MTL statements, and lines that start with no keyword
  const char* p = text.data();
  const char* const end = p + text.size();
  if (text.size() >= 3 && static_cast<unsigned char>(p[0]) == 0xEF && static_cast<unsigned char>(p[1]) == 0xBB &&
      static_cast<unsigned char>(p[2]) == 0xBF)
    p += 3;
  if (text.size() >= 2 && ((static_cast<unsigned char>(p[0]) == 0xFE && static_cast<unsigned char>(p[1]) == 0xFF) ||
                           (static_cast<unsigned char>(p[0]) == 0xFF && static_cast<unsigned char>(p[1]) == 0xFE)))
    throw InputError(fmt::format("{}: the file is UTF-16 encoded; MTL files must be ASCII or UTF-8", file));
  size_t line = 0;
  while (p < end) {
    ++line;
    const char* const line_start = p;
    p = skip_blanks(p, end);
    const char* kw = p;
    p = token_end(p, end);
    const std::string_view key(kw, size_t(p - kw));
    auto fail = [&](const char* at, const std::string& msg) {
      throw InputError(fmt::format("{}:{}:{}: {}", file, line, at - line_start + 1, msg));
    };
    if (key.empty() || key[0] == '#') {
      p = line_end(p, end);
    } else if (key == "newmtl") {
      ++statements;
      const char* b = skip_blanks(p, end);
      const char* e = argument_end(b, end);
      std::string name(b, e);
      if (!names.insert(name).second && duplicates++ == 0) first_duplicate = name, first_duplicate_line = line;
      out.push_back({std::move(name), Material{}});
      Material& m = out.back().material;
      m.ka = m.kd = m.ks = Rgb{0, 0, 0};
      m.ns = 1;
      has_kd = false;
      p = e;
      p = line_end(p, end);
    } else if (key == "Ka" || key == "Kd" || key == "Ks" || key == "Ns") {
      ++statements;
      if (out.empty()) fail(kw, fmt::format("`{}` before any `newmtl`", key));
      const char* const values = skip_blanks(p, end);
      if (key != "Ns" && (std::string_view(values, size_t(token_end(values, end) - values)) == "spectral" ||
                          std::string_view(values, size_t(token_end(values, end) - values)) == "xyz"))
        fail(values, fmt::format("`{} {}` colours are not supported (give r g b)", key,
                                 std::string_view(values, size_t(token_end(values, end) - values))));
      const size_t wanted = key == "Ns" ? 1 : 3;
      double c[3] = {0, 0, 0};
      size_t n = 0;
      for (; n < 3; ++n) {
        const NumberResult r = read_real(p, end, c[n]);
        if (r.status == NumberStatus::missing) break;
        if (r.status != NumberStatus::ok) fail(r.begin, fmt::format("`{}` value {} {}", key, n + 1, describe(r)));
        if (n + 1 > wanted) fail(r.begin, fmt::format("`{}` takes {} value{}", key, wanted, wanted == 1 ? "" : "s (r g b) or 1 (grey)"));
      }
      if (n == 0) fail(p, fmt::format("`{}` needs {}", key, key == "Ns" ? "a value" : "r g b (or one grey value)"));
      if (n == 2) fail(p, fmt::format("`{}` has 2 values; give r g b, or one value for grey", key));
      if (!at_statement_end(skip_blanks(p, end), end)) {
        const char* t = skip_blanks(p, end);
        fail(t, fmt::format("unexpected {} after the `{}` values", quote(t, token_end(t, end)), key));
      }
      if (n == 1) c[1] = c[2] = c[0];
      NamedMaterial& nm = out.back();
      for (size_t i = 0; i < wanted; ++i)
        if (!(c[i] >= 0) || !std::isfinite(float(c[i])))
          fail(values, fmt::format("material \"{}\": {} must be finite and >= 0 (got {})", nm.name, key, c[i]));
      if (key == "Ns") {
        nm.material.ns = float(c[0]);
      } else {
        const Rgb rgb{float(c[0]), float(c[1]), float(c[2])};
        (key == "Ka" ? nm.material.ka : key == "Kd" ? nm.material.kd : nm.material.ks) = rgb;
        if (key == "Kd") has_kd = true;
      }
      p = line_end(p, end);
    } else {
      std::string why = "unknown statement";
      for (const Skipped& s : skipped_kinds)
        if (key == s.kind) why = s.why, ++statements;
      if (!is_keyword(key)) {  // never quoted: it may be any file's text
        ++not_statements;
        p = next_line(line_end(p, end), end);
        continue;
      }
      // tinyobjloader's default: a diffuse map without a Kd makes Kd 0.6.
      if (key == "map_Kd" && !out.empty() && !has_kd) out.back().material.kd = Rgb{0.6f, 0.6f, 0.6f};
      const std::string kind = key.size() > 24 ? std::string(key.substr(0, 24)) + "..." : std::string(key);
      bool found = false;
      for (SkipCount& s : skips)
        if (s.kind == kind) {
          ++s.count;
          found = true;
        }
      if (!found && skips.size() < 32) skips.push_back({kind, why, 1});
      p = line_end(p, end);
    }
    p = next_line(p, end);
  }
  if (statements == 0 && (not_statements > 0 || !skips.empty())) {
    // Nothing of the format in it (`mtllib /etc/passwd`): one warning, nothing quoted.
    warnings.push_back(fmt::format("{}: not a material library (no MTL statement in {} lines); its materials get the "
                                   "default material",
                                   file, line));
    return out;
  }
  for (const SkipCount& s : skips)
    warnings.push_back(fmt::format("{}: skipped {} `{}` statement{} ({}: not used by the renderer)", file, s.count,
                                   s.kind, s.count == 1 ? "" : "s", s.why));
  if (not_statements > 0)
    warnings.push_back(fmt::format("{}: skipped {} line{} that start with no MTL keyword", file, not_statements,
                                   not_statements == 1 ? "" : "s"));
  if (duplicates > 0)
    warnings.push_back(fmt::format("{}:{}: material \"{}\" is defined again{}; the first definition of a name is "
                                   "used, the later ones are ignored",
                                   file, first_duplicate_line, unquoted(first_duplicate),
                                   duplicates == 1 ? std::string() : fmt::format(" ({} such repeated `newmtl` in all)", duplicates)));
  return out;
}

}  // namespace shadecast
