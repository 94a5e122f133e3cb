// SPDX-License-Identifier: Apache-2.0
// Which faces a vertex normal averages over where a file gives no `vn` (docs/model.md,
// "Smoothing groups and creases"): the scene key `normals` and `render --normals`.
#pragma once

#include <optional>
#include <span>
#include <string>

#include "shadecast/base/named_values.h"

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

// The kinds named by a word; a crease is named by its angle.
inline constexpr NamedValue<NormalsRule::Kind> normals_rule_names[] = {
    {NormalsRule::Kind::obj, "obj", "the file's smoothing groups"},
    {NormalsRule::Kind::all, "all", "every adjacent polygon"},
    {NormalsRule::Kind::faces, "faces", "each face its own normal"},
};
constexpr ValueTable<NormalsRule::Kind> value_table(NormalsRule::Kind) { return {"rule", normals_rule_names}; }
// "obj, all, faces or a crease angle in degrees, in (0, 180)": what the scene key and
// --normals accept, for their messages.
std::string normals_rule_expected();
// --normals' help, for every front end that offers it (the command line, the library's
// option_table and so Python's help()).
std::string normals_option_help();

// "obj", "all", "faces" or a crease angle in degrees ("30"), as `--normals` takes it;
// nullopt for anything else (an angle outside (0, 180) included).
std::optional<NormalsRule> parse_normals_rule(const std::string& s);
std::string to_string(const NormalsRule& r);

}  // namespace shadecast
