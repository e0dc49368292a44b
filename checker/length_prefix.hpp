#pragma once
/// The LEB128 length prefix both state stores put before each stored encoding.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <vector>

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

/// One writer's blocks of length-prefixed records (the concurrent stores give each worker
/// its own, so appending takes no lock). A record never moves once written.
struct PrefixedArena {
  std::vector<std::unique_ptr<std::uint8_t[]>> blocks;
  std::size_t used = 0, capacity = 0;  ///< Of the last block.
  std::size_t payload = 0;             ///< Record bytes, prefixes not counted.
  std::size_t bytes = 0;               ///< Of every block.

  /// Copies `record` in behind its prefix; a block, when one is needed, has `block` bytes
  /// (or the record's size, if larger). Returns where the prefix is.
  std::uint8_t* append(std::span<const std::uint8_t> record, std::size_t block) {
    std::uint8_t prefix[max_length_prefix];
    const std::size_t n = write_length_prefix(record.size(), prefix);
    const std::size_t need = n + record.size();
    if (used + need > capacity) {
      capacity = std::max(need, block);
      blocks.push_back(std::make_unique_for_overwrite<std::uint8_t[]>(capacity));
      bytes += capacity;
      used = 0;
    }
    std::uint8_t* p = blocks.back().get() + used;
    std::memcpy(p, prefix, n);
    if (!record.empty()) std::memcpy(p + n, record.data(), record.size());
    used += need;
    payload += record.size();
    return p;
  }
};

}  // namespace sortcheck::checker
