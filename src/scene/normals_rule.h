// Which faces a vertex normal averages over where a file gives no `vn` (docs/model.md,
// "Smoothing groups and creases"): the scene key `normals` and `render --normals`.
#pragma once

#include <optional>
#include <string>

namespace shadecast {

struct NormalsRule {
  enum class Kind {
    obj,    // the file's smoothing groups (`s N` / `s off`), one group where it has no `s` line
    all,    // the lecture's average over every adjacent polygon, `s` ignored
    faces,  // every face its own (Newell) normal
    crease  // faces meeting at more than crease_deg do not share a normal (auto smooth)
  };
  Kind kind = Kind::obj;
  float crease_deg = 0;  // crease only: in (0, 180)

  bool operator==(const NormalsRule&) const = default;
};

// "obj", "all", "faces" or a crease angle in degrees ("30"), as `--normals` takes it;
// nullopt for anything else (an angle outside (0, 180) included).
std::optional<NormalsRule> parse_normals_rule(const std::string& s);
std::string to_string(const NormalsRule& r);

}  // namespace shadecast
