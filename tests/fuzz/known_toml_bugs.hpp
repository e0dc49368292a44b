#pragma once
/// Inputs that reach a known bug, which the fuzzers skip so that they get past it
/// (docs/fuzzing.md "Skipped inputs"); its reproducers are under tests/fuzz/regressions/.
/// SORTCHECK_FUZZ_NO_SKIP=1 in the environment turns the skipping off (scripts/fuzz.sh
/// --regressions sets it). Remove the skip once the bug is fixed.
///
/// toml++ 3.3.0's is_non_ascii_horizontal_whitespace reaches TOML_UNREACHABLE (undefined
/// behaviour) for U+00A1..U+0499, U+2C5E..U+3057 but U+3000, and U+FB26..U+FEFE, wherever its
/// parser asks whether one is whitespace. config::check_toml_shape refuses such text before
/// toml++ reads it, but reads a quote inside a bare value (`a=2"§`, `h=1'Ґ`) as opening a
/// string, where toml++ reads on to the end of the value and asks. Skipped: such a code point
/// after a quote inside a bare key or value, on the same line.

#include <cstdlib>
#include <string_view>

namespace sortcheck::fuzz {

/// Whether `toml` is in the class above, and the skipping is on.
[[nodiscard]] inline bool hits_known_toml_bug(std::string_view toml) {
  static const bool skip = [] {
    const char* v = std::getenv("SORTCHECK_FUZZ_NO_SKIP");
    return v == nullptr || std::string_view(v) != "1";
  }();
  if (!skip) return false;
  // Where toml++ is, roughly: comments, the four kinds of strings, and bare keys and values.
  enum class At { Code, Comment, Basic, Literal, LongBasic, LongLiteral } at = At::Code;
  char last = '\n';  // The last code byte but blanks: whether a key or value may start.
  bool token = false;         // In a bare key or value (`1"x`, `a.b`): a quote opens nothing.
  bool quote_in_token = false;  // Such a quote on this line.
  for (std::size_t i = 0; i < toml.size(); ++i) {
    const std::string_view rest = toml.substr(i);
    const auto b = [&](std::size_t k) { return static_cast<unsigned char>(rest[k]); };
    const bool newline = b(0) == '\n';
    const bool starts = std::string_view("\n=[,{.").find(last) != std::string_view::npos;
    std::size_t skip_over = 0;  // Bytes of a delimiter or escape, after this one.
    switch (at) {
      case At::Code:
        if (token && std::string_view(" \t\r\n]},#").find(rest[0]) != std::string_view::npos)
          token = false;
        if (token) {
          quote_in_token = quote_in_token || b(0) == '"' || b(0) == '\'';
          break;
        }
        if (b(0) == '#') {
          at = At::Comment;
        } else if (starts && rest.starts_with("\"\"\"")) {
          at = At::LongBasic;
          skip_over = 2;
        } else if (starts && rest.starts_with("'''")) {
          at = At::LongLiteral;
          skip_over = 2;
        } else if (starts && b(0) == '"') {
          at = At::Basic;
        } else if (starts && b(0) == '\'') {
          at = At::Literal;
        } else if (std::string_view(" \t\r\n=[]{},.").find(rest[0]) == std::string_view::npos) {
          token = true;
        }
        break;
      case At::Comment:
        if (newline) at = At::Code;
        break;
      case At::Basic:
        if (b(0) == '\\') skip_over = 1;
        else if (b(0) == '"' || newline) at = At::Code;
        break;
      case At::Literal:
        if (b(0) == '\'' || newline) at = At::Code;
        break;
      case At::LongBasic:
        if (rest.starts_with("\\\"") || rest.starts_with("\\\\")) {
          skip_over = 1;
        } else if (rest.starts_with("\"\"\"")) {
          at = At::Code;
          skip_over = 2;
        }
        break;
      case At::LongLiteral:
        if (rest.starts_with("'''")) {
          at = At::Code;
          skip_over = 2;
        }
        break;
    }
    i += skip_over;
    if (newline) quote_in_token = false;
    if (newline || (at == At::Code && b(0) != ' ' && b(0) != '\t')) last = newline ? '\n' : rest[0];
    if (!quote_in_token || b(0) < 0xC0) continue;
    char32_t cp = 0;  // The UTF-8 sequence's code point; longer ones are outside the ranges.
    if (b(0) < 0xE0 && rest.size() > 1)
      cp = static_cast<char32_t>(((b(0) & 0x1F) << 6) | (b(1) & 0x3F));
    else if (b(0) < 0xF0 && rest.size() > 2)
      cp = static_cast<char32_t>(((b(0) & 0x0F) << 12) | ((b(1) & 0x3F) << 6) | (b(2) & 0x3F));
    if ((cp >= 0xA1 && cp <= 0x499) || (cp >= 0x2C5E && cp <= 0x3057 && cp != 0x3000) ||
        (cp >= 0xFB26 && cp <= 0xFEFE))
      return true;
  }
  return false;
}

}  // namespace sortcheck::fuzz
