// SPDX-License-Identifier: Apache-2.0
#include "scene/normals_rule.h"

#include <charconv>

#include <fmt/format.h>

namespace shadecast {

std::string normals_option_help() {
  return "Override where vertex normals average (no vn): " + described<NormalsRule::Kind>() +
         ", or a crease angle in degrees";
}
std::string normals_rule_expected() { return names_of<NormalsRule::Kind>(", ", ", ") + " or a crease angle in degrees, in (0, 180)"; }

std::optional<NormalsRule> parse_normals_rule(const std::string& s) {
  if (const auto kind = value_named<NormalsRule::Kind>(s)) return NormalsRule{*kind, 0};
  float deg = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), deg);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size() || !(deg > 0 && deg < 180)) return std::nullopt;
  return NormalsRule{NormalsRule::Kind::crease, deg};
}

std::string to_string(const NormalsRule& r) {
  if (r.kind == NormalsRule::Kind::crease) return fmt::format("{:g}", r.crease_deg);
  return name_of(r.kind);
}

}  // namespace shadecast
