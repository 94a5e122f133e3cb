// SPDX-License-Identifier: Apache-2.0
// Every enum a user names (a scene key, a command-line value, a Python keyword) is one
// table of {value, name, help}, written once beside the enum: to_string, the parsers,
// their "expected ..." messages, --help's value forms, and (through
// tests/test_value_tables.cpp) the scene schema's `enum` lists and defaults and the
// Python stub's Literal[...] types all read it. An enum's header makes its table known to
// these helpers by one function found by argument-dependent lookup, `value_table(E)`,
// which also gives the noun the messages call a value ("unknown mode ...").
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace shadecast {

template <class E>
struct NamedValue {
  E value;
  const char* name;  // as the scene file, the command line and Python spell it
  const char* help;  // what it means, for --help and the docs
};

template <class E>
struct ValueTable {
  const char* noun;  // what one value is called in messages: "mode", "filter"
  std::span<const NamedValue<E>> values;
};

// The table of E (value_table(E{}), defined beside E).
template <class E>
constexpr std::span<const NamedValue<E>> table_of() {
  return value_table(E{}).values;
}

// The name of `v` in its table ("?" for a value outside it).
template <class E>
constexpr const char* name_of(E v) {
  for (const NamedValue<E>& n : table_of<E>())
    if (n.value == v) return n.name;
  return "?";
}

// The value named `s`, or nullopt.
template <class E>
constexpr std::optional<E> value_named(std::string_view s) {
  for (const NamedValue<E>& n : table_of<E>())
    if (s == n.name) return n.value;
  return std::nullopt;
}

// The names joined by `separator`, the last two by `last` ("none, flat, gouraud or
// phong" for the messages, "none|flat|gouraud|phong" for --help's value form).
template <class E>
std::string names_of(std::string_view separator = ", ", std::string_view last = " or ") {
  const auto table = table_of<E>();
  std::string out;
  for (size_t i = 0; i < table.size(); ++i) {
    if (i > 0) out += i + 1 == table.size() ? last : separator;
    out += table[i].name;
  }
  return out;
}

// "none (I = kd, unlit), flat (...), ...": each name with its help, for --help.
template <class E>
std::string described() {
  std::string out;
  for (const NamedValue<E>& n : table_of<E>()) {
    if (!out.empty()) out += ", ";
    out += std::string(n.name) + " (" + n.help + ")";
  }
  return out;
}

// Optimal string alignment distance (Damerau-Levenshtein without repeated edits): a
// typo's swapped pair of letters counts once, as a reader sees it ("phnog", "--widht").
inline size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i)
    for (size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1])});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// The name among `names` nearest to `typed`, or "" when none is near enough to suggest
// (at most two edits, or a third of its length: beyond that a guess misleads). The one
// did-you-mean rule of commands, options and values alike.
template <class Names>
std::string closest_name(std::string_view typed, const Names& names) {
  std::string best;
  size_t best_distance = std::max<size_t>(2, typed.size() / 3) + 1;
  for (const auto& n : names) {
    const size_t d = edit_distance(typed, n);
    if (d < best_distance) best = n, best_distance = d;
  }
  return best;
}

// The one message for a name not in the table, after its field or option, with the
// nearest name where there is one: `unknown mode "gourad" (expected none, flat,
// gouraud or phong); did you mean "gouraud"?`.
template <class E>
std::string unknown_name(std::string_view given) {
  std::vector<std::string_view> names;
  for (const NamedValue<E>& n : table_of<E>()) names.push_back(n.name);
  const std::string nearest = closest_name(given, names);
  return std::string("unknown ") + value_table(E{}).noun + " \"" + std::string(given) + "\" (expected " + names_of<E>() +
         ")" + (nearest.empty() ? "" : "; did you mean \"" + nearest + "\"?");
}

// The table's values in its order, as an array (for loops over every value).
template <class E, size_t N>
constexpr std::array<E, N> values_of(const NamedValue<E> (&table)[N]) {
  std::array<E, N> out{};
  for (size_t i = 0; i < N; ++i) out[i] = table[i].value;
  return out;
}

}  // namespace shadecast
