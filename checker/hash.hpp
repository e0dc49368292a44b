#pragma once
/// A fixed-seed 64-bit hash over bytes: stable across runs and platforms of one endianness.

#include <bit>
#include <cstdint>
#include <cstring>
#include <span>

namespace sortcheck::checker {

[[nodiscard]] inline std::uint64_t mix64(std::uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdULL;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ULL;
  x ^= x >> 33;
  return x;
}

namespace detail {
inline constexpr std::uint64_t hash_p1 = 0x9e3779b185ebca87ULL;
inline constexpr std::uint64_t hash_p2 = 0xc2b2ae3d27d4eb4fULL;
/// xxHash64's round: one word into one lane.
[[nodiscard]] inline std::uint64_t hash_round(std::uint64_t acc, std::uint64_t w) {
  return std::rotl(acc + w * hash_p2, 31) * hash_p1;
}
[[nodiscard]] inline std::uint64_t load64(const std::uint8_t* p) {
  std::uint64_t w;
  std::memcpy(&w, p, 8);
  return w;
}
/// The `n` < 8 bytes at `p` as a little-endian word, zero above them (what a memcpy into a
/// zeroed word gives on a little-endian machine), in at most two loads, without a call.
[[nodiscard]] inline std::uint64_t load_tail(const std::uint8_t* p, std::size_t n) {
  const auto load32 = [](const std::uint8_t* q) {
    std::uint32_t w;
    std::memcpy(&w, q, 4);
    return std::uint64_t{w};
  };
  if (n >= 4)  // Bytes [0, 4), then [4, n) from the last four.
    return load32(p) | (load32(p + n - 4) >> (8 * (8 - n))) << 32;
  if (n == 0) return 0;
  // Bytes 0, n / 2 and n - 1: each of the one to three, some read twice.
  return std::uint64_t{p[0]} | std::uint64_t{p[n / 2]} << (8 * (n / 2)) |
         std::uint64_t{p[n - 1]} << (8 * (n - 1));
}
}  // namespace detail

/// Hashes `bytes` sixteen at a time in two independent lanes; the length is folded in so
/// prefixes differ.
[[nodiscard]] inline std::uint64_t hash_bytes(std::span<const std::uint8_t> bytes) {
  using detail::hash_round, detail::load64;
  const std::uint8_t* p = bytes.data();
  const std::size_t n = bytes.size();
  std::uint64_t a = 0x9e3779b97f4a7c15ULL ^ n, b = 0x60bee2bee120fc15ULL;
  std::size_t i = 0;
  for (; i + 16 <= n; i += 16) {
    a = hash_round(a, load64(p + i));
    b = hash_round(b, load64(p + i + 8));
  }
  if (i + 8 <= n) {
    a = hash_round(a, load64(p + i));
    i += 8;
  }
  b = hash_round(b, detail::load_tail(p + i, n - i));
  return mix64(a ^ std::rotl(b, 27));
}

}  // namespace sortcheck::checker
