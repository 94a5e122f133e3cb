// SPDX-License-Identifier: Apache-2.0
// The strict token and number scanning shared by the OBJ and MTL readers (docs/obj.md).
// Text is a [p, end) range, not NUL-terminated (it may be a memory-mapped file). A line
// ends at "\n", "\r\n" or a lone "\r"; blanks are spaces and tabs. A token ends at a
// blank, a line end or the end of the text; a `#` that starts a token starts a comment
// that runs to the end of the line.
//
// Numbers go through fast_float (correctly rounded, like strtod, but locale-free and
// strict): the whole token must be the number, so `1,5`, `0x`, `abc` and an empty token
// are errors, and `nan` / `inf` are read and then refused as non-finite by the callers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <system_error>

#include <fast_float/fast_float.h>

namespace shadecast::text {

inline bool is_blank(char c) { return c == ' ' || c == '\t'; }
inline bool is_eol(char c) { return c == '\n' || c == '\r'; }
// The end of a token: a blank, a line end (or the end of the text, checked by callers).
inline bool is_token_end(char c) { return is_blank(c) || is_eol(c); }

inline const char* skip_blanks(const char* p, const char* end) {
  while (p < end && is_blank(*p)) ++p;
  return p;
}
inline const char* token_end(const char* p, const char* end) {
  while (p < end && !is_token_end(*p)) ++p;
  return p;
}
// A statement's keyword (OBJ and MTL alike): the first token after the line's leading
// blanks; `p` is left just past it.
inline std::string_view keyword_at(const char*& p, const char* end) {
  const char* const kw = skip_blanks(p, end);
  p = token_end(kw, end);
  return {kw, size_t(p - kw)};
}
inline const char* line_end(const char* p, const char* end) {
  while (p < end && !is_eol(*p)) ++p;
  return p;
}
// Past the line end at p ("\r\n", "\n" or "\r"); p must be at a line end or `end`.
inline const char* next_line(const char* p, const char* end) {
  if (p < end && *p == '\r') ++p;
  if (p < end && *p == '\n') ++p;
  return p;
}
// True where nothing but blanks (and a comment) is left on the line.
inline bool at_statement_end(const char* p, const char* end) { return p >= end || is_eol(*p) || *p == '#'; }

// Where a statement's free text (a `usemtl` / `newmtl` name, `mtllib`'s file names) ends:
// at the line end or at a comment (a `#` that starts a token, docs/obj.md), with the
// blanks before it trimmed. `usemtl red # c` names "red".
inline const char* argument_end(const char* b, const char* end) {
  const char* e = b;
  while (e < end && !is_eol(*e) && !(*e == '#' && (e == b || is_blank(e[-1])))) ++e;
  while (e > b && is_blank(e[-1])) --e;
  return e;
}

// Whether a skipped statement's first token may be named in a warning (cut to 24
// bytes): a letter, then letters, digits or `_`. Any other first token (a line of
// /etc/passwd named by `mtllib`) is counted, never quoted: a warning must not echo a
// file's contents.
inline bool is_keyword(std::string_view k) {
  auto letter = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  if (k.empty() || !letter(k[0])) return false;
  for (const char c : k)
    if (!letter(c) && !(c >= '0' && c <= '9') && c != '_') return false;
  return true;
}

// Text from a file made safe for a message: every byte but printable ASCII (control
// bytes, DEL, and every byte >= 0x80, so that a binary file's bytes, a stray C1 control
// or a bidirectional override in UTF-8 never reach the terminal) and the quote and
// backslash written \xNN. A UTF-8 name is escaped too: readable, if not pretty.
inline std::string escaped(std::string_view s) {
  std::string out;
  for (const char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7F || u == '"' || u == '\\') {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 15];
    } else {
      out += c;
    }
  }
  return out;
}

// A name for a message that quotes it itself: at most 40 bytes, escaped.
inline std::string unquoted(std::string_view s) {
  std::string out = escaped(s.substr(0, 40));
  if (s.size() > 40) out += "...";
  return out;
}
// A token quoted for a message (built by appending: GCC 12 warns -Wrestrict, falsely,
// on a chain of operator+ here).
inline std::string quote(const char* b, const char* e) {
  std::string out = "\"";
  out += unquoted(std::string_view(b, size_t(e - b)));
  out += '"';
  return out;
}

enum class NumberStatus { ok, missing, not_a_number, trailing, not_finite };

struct NumberResult {
  NumberStatus status;
  const char* begin;  // the token (for messages)
  const char* end;
};

// Reads one real at p (blanks before it skipped); on success p is past the number.
// `+` is accepted before a digit or a dot (fast_float itself takes only `-`).
inline NumberResult read_real(const char*& p, const char* end, double& out) {
  p = skip_blanks(p, end);
  if (at_statement_end(p, end)) return {NumberStatus::missing, p, p};
  const char* const tok = p;
  const char* q = p;
  if (*q == '+' && q + 1 < end && (q[1] == '.' || (q[1] >= '0' && q[1] <= '9'))) ++q;
  const auto r = fast_float::from_chars(q, end, out);
  if (r.ec == std::errc::invalid_argument || r.ptr == q) return {NumberStatus::not_a_number, tok, token_end(tok, end)};
  if (r.ptr < end && !is_token_end(*r.ptr)) return {NumberStatus::trailing, tok, token_end(tok, end)};
  p = r.ptr;
  // fast_float reads nan and inf; an out-of-range literal (1e999) is infinite too.
  if (r.ec != std::errc() || !(out - out == 0)) return {NumberStatus::not_finite, tok, p};
  return {NumberStatus::ok, tok, p};
}

// What went wrong with a number, for a message ("`v` coordinate 2 ...").
inline std::string describe(const NumberResult& r) {
  const std::string tok = quote(r.begin, r.end);
  switch (r.status) {
    case NumberStatus::missing: return "is missing";
    case NumberStatus::not_finite: return tok + " is not a finite number";
    case NumberStatus::trailing:
    case NumberStatus::not_a_number: {
      std::string_view t(r.begin, size_t(r.end - r.begin));
      if (t.find(',') != std::string_view::npos)
        return tok + " is not a number (a decimal comma? OBJ and MTL numbers use a point)";
      if (r.status == NumberStatus::trailing) return tok + " is not a number (characters after the number)";
      return tok + " is not a number";
    }
    case NumberStatus::ok: break;
  }
  return "";
}

}  // namespace shadecast::text
