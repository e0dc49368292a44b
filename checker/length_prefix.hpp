#pragma once
/// The LEB128 length prefix both state stores put before each stored encoding.

#include <cstddef>
#include <cstdint>
#include <span>

namespace sortcheck::checker {

/// Longest prefix of a 64-bit length.
inline constexpr std::size_t max_length_prefix = 10;

/// Writes the prefix of `length` to `out` (at least max_length_prefix bytes); returns its size.
inline std::size_t write_length_prefix(std::size_t length, std::uint8_t* out) {
  std::size_t n = 0;
  for (std::size_t v = length;; v >>= 7) {
    out[n++] = static_cast<std::uint8_t>((v & 0x7F) | (v >= 0x80 ? 0x80 : 0));
    if (v < 0x80) return n;
  }
}

/// The bytes a prefixed record at `p` holds.
[[nodiscard]] inline std::span<const std::uint8_t> read_length_prefixed(const std::uint8_t* p) {
  std::size_t length = 0;
  for (int shift = 0;; shift += 7) {
    const std::uint8_t b = *p++;
    length |= static_cast<std::size_t>(b & 0x7F) << shift;
    if ((b & 0x80) == 0) break;
  }
  return {p, length};
}

}  // namespace sortcheck::checker
