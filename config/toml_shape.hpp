#pragma once
/// What a TOML file may be before toml++ reads it (docs/scenario-format.md "Limits"): toml++
/// recurses on nesting, so a deep document would overflow the stack, and it reaches undefined
/// behaviour on some non-ASCII text where TOML allows none.

#include <cstddef>
#include <string>
#include <string_view>

namespace sortcheck::config {

/// Bytes in one scenario, family or random-family file.
inline constexpr std::size_t max_file_bytes = std::size_t{16} << 20;
/// Nesting of arrays and tables, and parts of one dotted key.
inline constexpr int max_toml_nesting = 32;

/// Throws ScenarioError ("ORIGIN:LINE: ...") for a file too large, nested too deep, a dotted
/// key of too many parts, a non-ASCII character outside a string or a comment, or one after
/// a backslash in a multi-line basic string (what toml++ 3.3 cannot read safely).
void check_toml_shape(std::string_view text, const std::string& origin);

}  // namespace sortcheck::config
