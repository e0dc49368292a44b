#pragma once
/// The visited sets: full encoded states, never bare fingerprints, so a hash collision can
/// never drop a state. Each state gets a dense id in insertion order, its parent's id and
/// the index of the action that reached it (LTSmin's `parent_ofs`), from which a trace is
/// rebuilt by replay.
///
/// `StateStore` keeps each state's bytes whole. `TreeStore` (checker/tree_store.hpp) keeps
/// a state as a tree of shared parts and is what the explorer uses for a model that splits
/// its encoding.

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "checker/chunked_array.hpp"
#include "checker/process_memory.hpp"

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

/// Open addressing with linear probing from 64-bit hashes to dense ids. A slot is one word,
/// 32 hash bits beside the id, so a probe touches one cache line and most need no look at
/// the entry itself; its home is the hash's top bits, so growing re-homes every id from its
/// slot alone. The table asks for transparent huge pages, which spares its random probes
/// most TLB misses.
class HashIndex {
 public:
  HashIndex();

  /// The id of the entry with hash `h` for which `same(id)` holds; if none, `size` (the
  /// entry count, which the caller then appends) is recorded as the new id. `rehash(id)`
  /// gives an entry's hash again, needed only once the table passes 2^32 slots.
  template <class Same, class Rehash>
  std::pair<StateId, bool> find_or_add(std::uint64_t h, std::size_t size, Same same,
                                       Rehash rehash) {
    // Keep the load factor at or below 3/4, unless the budget refuses the doubling.
    if ((size + 1) * 4 > (mask_ + 1) * 3 && may_grow(size)) grow(size, rehash);
    const std::uint64_t tag = h >> 32;
    for (std::size_t slot = h >> (64 - bits_);; slot = (slot + 1) & mask_) {
      const std::uint64_t entry = table_[slot];
      if (entry == empty_slot) {
        const auto new_id = static_cast<StateId>(size);
        table_[slot] = (h & ~std::uint64_t{0xFFFFFFFF}) | new_id;
        return {new_id, true};
      }
      if ((entry >> 32) == tag && same(static_cast<StateId>(entry))) {
        return {static_cast<StateId>(entry), false};
      }
    }
  }

  [[nodiscard]] std::size_t memory_bytes() const { return (mask_ + 1) * sizeof(std::uint64_t); }
  /// Doublings are asked of `budget` (which must outlive the index); none: always allowed.
  void set_budget(GrowthBudget* budget) { budget_ = budget; }

 private:
  static constexpr std::uint64_t empty_slot = ~std::uint64_t{0};
  /// Past 15/16 the table grows whatever the budget says: linear probing needs room.
  [[nodiscard]] bool may_grow(std::size_t size) {
    return budget_ == nullptr || (size + 1) * 16 > (mask_ + 1) * 15 ||
           budget_->allows(2 * memory_bytes());
  }
  /// Doubles the table. Up to 2^32 slots each old slot's stored high hash half is its new
  /// home (walked in order, so the new table fills nearly in order too); beyond, every
  /// entry is hashed again.
  template <class Rehash>
  void grow(std::size_t size, Rehash rehash) {
    const int bits = bits_ + 1;
    if (bits <= 32) return regrow_from_slots();
    const std::size_t mask = (std::size_t{1} << bits) - 1;
    auto table = empty_table(mask + 1);
    for (StateId id = 0; id < size; ++id) place(table.get(), mask, bits, rehash(id), id);
    install(std::move(table), bits);
  }
  void regrow_from_slots();
  void install(PageBuffer<std::uint64_t> table, int bits);
  static void place(std::uint64_t* table, std::size_t mask, int bits, std::uint64_t h, StateId id);
  [[nodiscard]] static PageBuffer<std::uint64_t> empty_table(std::size_t slots);

  PageBuffer<std::uint64_t> table_;
  std::size_t mask_ = 0;  ///< Slots - 1.
  int bits_ = 0;          ///< log2 of the slot count.
  GrowthBudget* budget_ = nullptr;
};

/// An insert-only set of byte strings with dense ids. Strings live in an arena of blocks
/// growing to 2 MiB (huge pages where offered), each prefixed by its length.
class ByteTable {
 public:
  /// Inserts `bytes` (hashed to `h`) if absent. Returns its id and whether it was new.
  std::pair<StateId, bool> insert(std::span<const std::uint8_t> bytes, std::uint64_t h);
  [[nodiscard]] std::span<const std::uint8_t> bytes(StateId id) const;
  [[nodiscard]] std::size_t size() const { return where_.size(); }
  [[nodiscard]] std::size_t memory_bytes() const;
  /// Bytes of the strings alone.
  [[nodiscard]] std::size_t payload_bytes() const { return payload_; }
  void set_budget(GrowthBudget* budget) { index_.set_budget(budget); }

 private:
  static constexpr int block_bits = 21;  // One huge page.
  static constexpr std::size_t block_bytes = std::size_t{1} << block_bits;
  [[nodiscard]] std::uint64_t append(std::span<const std::uint8_t> bytes);

  HashIndex index_;
  std::vector<PageBuffer<std::uint8_t>> arena_;
  std::size_t arena_used_ = 0;      ///< Bytes used in the last block.
  std::size_t arena_capacity_ = 0;  ///< The last block's size.
  std::size_t arena_bytes_ = 0;     ///< All blocks' sizes.
  std::size_t payload_ = 0;
  ChunkedArray<std::uint64_t> where_;  ///< Block << 21 | offset of the length prefix.
};

/// The visited set as whole byte strings: a `ByteTable` and a parent per state.
class StateStore {
 public:
  /// Inserts `bytes` if absent. Returns its id and whether it was new.
  std::pair<StateId, bool> insert(std::span<const std::uint8_t> bytes, Parent parent);

  [[nodiscard]] std::span<const std::uint8_t> bytes(StateId id) const { return table_.bytes(id); }
  /// The bytes of state `id`, into `out` (replacing what it held).
  void read(StateId id, std::vector<std::uint8_t>& out) const;
  [[nodiscard]] Parent parent(StateId id) const { return parents_[id]; }
  [[nodiscard]] std::size_t size() const { return table_.size(); }

  /// Bytes held by the store's own containers (arena, offsets, parents, table).
  [[nodiscard]] std::size_t memory_bytes() const {
    return table_.memory_bytes() + parents_.memory_bytes();
  }
  /// Bytes of encoded state data alone.
  [[nodiscard]] std::size_t payload_bytes() const { return table_.payload_bytes(); }
  /// The budget the index's doublings ask (GrowthBudget).
  void set_budget(GrowthBudget* budget) { table_.set_budget(budget); }

 private:
  ByteTable table_;
  ChunkedArray<Parent> parents_;
};

}  // namespace sortcheck::checker
