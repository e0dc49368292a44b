#pragma once
/// The visited set: full encoded states, never bare fingerprints, so a hash collision can
/// never drop a state. Each state gets a dense id in insertion order, its parent's id and
/// the index of the action that reached it (LTSmin's `parent_ofs`), from which a trace is
/// rebuilt by replay.

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "checker/chunked_array.hpp"

namespace sortcheck::checker {

using StateId = std::uint32_t;
inline constexpr StateId no_state = std::numeric_limits<StateId>::max();

/// How a state was first reached: from `parent` by its `action`-th action, or, for an
/// initial state (`parent == no_state`), as the `action`-th initial state.
struct Parent {
  StateId parent = no_state;
  std::uint32_t action = 0;
};

/// Frees memory from the store's page allocator.
struct PageFree {
  void operator()(void* p) const noexcept;
};
template <class T>
using PageBuffer = std::unique_ptr<T[], PageFree>;

/// An insert-only set of byte strings with dense ids. Strings live in an arena of 2 MiB
/// blocks, each prefixed by its length; open addressing with linear probing maps hashes to
/// ids. A slot is one word, 32 hash bits beside the id, so a probe touches one cache line
/// and most need no byte comparison; its home is the hash's top bits, so growing re-homes
/// every id from its slot alone. Blocks and table ask for transparent huge pages, which
/// spares the table's random probes most TLB misses.
class StateStore {
 public:
  StateStore();

  /// Inserts `bytes` if absent. Returns its id and whether it was new.
  std::pair<StateId, bool> insert(std::span<const std::uint8_t> bytes, Parent parent);

  [[nodiscard]] std::span<const std::uint8_t> bytes(StateId id) const;
  [[nodiscard]] Parent parent(StateId id) const { return records_[id].parent; }
  [[nodiscard]] std::size_t size() const { return records_.size(); }

  /// Bytes held by the store's own containers (arena, offsets, parents, table).
  [[nodiscard]] std::size_t memory_bytes() const;
  /// Bytes of encoded state data alone.
  [[nodiscard]] std::size_t payload_bytes() const { return payload_; }

 private:
  void grow();
  [[nodiscard]] bool equal(StateId id, std::span<const std::uint8_t> bytes) const;

  struct Record {
    std::uint64_t where;  // Block << 20 | offset of the length prefix.
    Parent parent;
  };
  static constexpr int block_bits = 21;  // One huge page.
  static constexpr std::size_t block_bytes = std::size_t{1} << block_bits;

  [[nodiscard]] std::uint64_t append(std::span<const std::uint8_t> bytes);

  std::vector<PageBuffer<std::uint8_t>> arena_;
  std::size_t arena_used_ = block_bytes;  // Bytes used in the last block.
  std::size_t payload_ = 0;
  ChunkedArray<Record> records_;
  /// slot -> hash >> 32 in the high half, the id (or no_state) in the low half.
  PageBuffer<std::uint64_t> table_;
  std::size_t mask_ = 0;  ///< Slots - 1.
  int bits_ = 0;          ///< log2 of the slot count.
};

}  // namespace sortcheck::checker
