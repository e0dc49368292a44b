#pragma once
/// Inputs that reach a known bug of toml++ 3.3.0, which the fuzzers skip so that they get
/// past it (docs/fuzzing.md "Skipped inputs"); its reproducers are under
/// tests/fuzz/regressions/. SORTCHECK_FUZZ_NO_SKIP=1 in the environment turns the skipping
/// off (scripts/fuzz.sh --regressions sets it).
///
/// is_non_ascii_horizontal_whitespace reaches TOML_UNREACHABLE (undefined behaviour) for
/// U+00A1..U+0499 and U+FB26..U+FEFE wherever the parser asks whether one is whitespace:
/// `x = 1Т`, or a bare `§`. Skipped: such a code point before any `#` on its line, so
/// outside comments, roughly (inside strings too).

#include <cstdlib>
#include <string_view>

namespace sortcheck::fuzz {

/// Whether `toml` has such a code point outside comments, and the skipping is on.
[[nodiscard]] inline bool hits_known_toml_bug(std::string_view toml) {
  static const bool skip = [] {
    const char* v = std::getenv("SORTCHECK_FUZZ_NO_SKIP");
    return v == nullptr || std::string_view(v) != "1";
  }();
  if (!skip) return false;
  bool comment = false;
  for (std::size_t i = 0; i < toml.size(); ++i) {
    const auto b = [&](std::size_t k) { return static_cast<unsigned char>(toml[i + k]); };
    if (b(0) == '\n') comment = false;
    if (b(0) == '#') comment = true;
    if (comment || b(0) < 0xC0) continue;
    char32_t cp = 0;  // The UTF-8 sequence's code point; longer ones are outside the ranges.
    if (b(0) < 0xE0 && i + 1 < toml.size())
      cp = static_cast<char32_t>(((b(0) & 0x1F) << 6) | (b(1) & 0x3F));
    else if (b(0) < 0xF0 && i + 2 < toml.size())
      cp = static_cast<char32_t>(((b(0) & 0x0F) << 12) | ((b(1) & 0x3F) << 6) | (b(2) & 0x3F));
    if ((cp >= 0xA1 && cp <= 0x499) || (cp >= 0xFB26 && cp <= 0xFEFE)) return true;
  }
  return false;
}

}  // namespace sortcheck::fuzz
