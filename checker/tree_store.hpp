#pragma once
/// The visited set as a tree of shared parts (tree compression: Blom, Lisser, van de Pol,
/// Weber, "A database approach to distributed state-space generation", 2009; LTSmin's
/// tree database). The model splits each state's encoding into K parts; each part is kept
/// once in a table of its own, each pair of sibling ids once in the table of their node,
/// and a state is the id of its root pair. An action that changes a few parts adds a few
/// nodes at most, so a state costs about its root pair, its slot and its parent, whatever
/// the size of its encoding. Full states, never fingerprints: `read` rebuilds the exact
/// bytes, and equal ids mean equal bytes.

#include <cstdint>
#include <cstring>
#include <span>
#include <utility>
#include <vector>

#include "checker/chunked_array.hpp"
#include "checker/hash.hpp"
#include "checker/state_store.hpp"

namespace sortcheck::checker {

/// What both tree stores use: a node's pair of child ids, its hash, part comparison.
namespace tree_detail {
[[nodiscard]] inline std::uint64_t pair_of(StateId left, StateId right) {
  return static_cast<std::uint64_t>(right) << 32 | left;
}
[[nodiscard]] inline std::uint64_t hash_pair(std::uint64_t pair) {
  return mix64(pair + 0x9e3779b97f4a7c15ULL);
}
/// Whether the `n` bytes at `a` and `b` are equal; parts are short, so up to 16 bytes are
/// compared in two (overlapping) words each, without a call.
[[nodiscard]] inline bool same_bytes(const std::uint8_t* a, const std::uint8_t* b, std::size_t n) {
  const auto word = [](const std::uint8_t* p) {
    std::uint64_t w;
    std::memcpy(&w, p, sizeof w);
    return w;
  };
  const auto half = [](const std::uint8_t* p) {
    std::uint32_t w;
    std::memcpy(&w, p, sizeof w);
    return w;
  };
  if (n >= 8 && n <= 16) return word(a) == word(b) && word(a + n - 8) == word(b + n - 8);
  if (n >= 4 && n < 8) return half(a) == half(b) && half(a + n - 4) == half(b + n - 4);
  if (n < 4) {
    for (std::size_t i = 0; i < n; ++i)
      if (a[i] != b[i]) return false;
    return true;
  }
  return std::memcmp(a, b, n) == 0;
}
/// Whether a part is the base state's own, so its leaf id is the base's: the shortcut by
/// which an insert stores only the parts a successor changed.
[[nodiscard]] inline bool same_as_base(StateId base_id, std::span<const std::uint8_t> part,
                                       const std::uint8_t* base_part, std::uint32_t base_size) {
  return base_id != no_state && part.size() == base_size &&
         same_bytes(part.data(), base_part, part.size());
}
}  // namespace tree_detail

/// The pair last met in each of a few thousand buckets, with its id: a cache in front of a
/// node's index. A successor's pairs were mostly met a few expansions before (two
/// independent actions taken in the other order), and the cache answers them without the
/// index's cache misses. Exact: an entry is a pair and the id the index gave it.
class RecentPairs {
 public:
  /// The id cached for `pair`, whose hash is `h`, or no_state.
  [[nodiscard]] StateId find(std::uint64_t pair, std::uint64_t h) const {
    const Entry& e = entries_[h & (size - 1)];
    return e.pair == pair ? e.id : no_state;
  }
  void remember(std::uint64_t pair, std::uint64_t h, StateId id) {
    entries_[h & (size - 1)] = {pair, id};
  }
  [[nodiscard]] static constexpr std::size_t memory_bytes() { return size * sizeof(Entry); }

 private:
  static constexpr std::size_t size = 4096;
  struct Entry {
    std::uint64_t pair = ~std::uint64_t{0};  // No pair: ids are below no_state.
    StateId id = no_state;
  };
  std::vector<Entry> entries_ = std::vector<Entry>(size);
};

/// The balanced binary tree over K parts that the tree stores share. Slots 0..K-1 are the
/// leaves, then the nodes, children before parents; the root is the last slot (leaf 0
/// when K is 1).
struct TreeLayout {
  /// The tree over `leaves` parts (at least 1).
  explicit TreeLayout(std::size_t leaves);
  std::size_t parts;
  std::vector<std::pair<std::size_t, std::size_t>> nodes;  ///< Each node's child slots.
  [[nodiscard]] std::size_t slots() const { return parts + nodes.size(); }
  [[nodiscard]] std::size_t root() const { return slots() - 1; }
};

class TreeStore {
 public:
  /// A store for encodings in `parts` parts (at least 1).
  explicit TreeStore(std::size_t parts);

  /// Inserts the state `bytes`, whose part k ends at offset `part_ends[k]`, if absent.
  /// Returns its id and whether it was new.
  std::pair<StateId, bool> insert(std::span<const std::uint8_t> bytes,
                                  std::span<const std::uint32_t> part_ends, Parent parent);

  /// The bytes of state `id`, into `out` (replacing what it held). The state becomes the
  /// base of the inserts that follow: a part equal to the base's part, and a node whose
  /// children are the base's, are not looked up again (a successor shares most parts with
  /// the state it was expanded from).
  void read(StateId id, std::vector<std::uint8_t>& out);
  [[nodiscard]] Parent parent(StateId id) const { return parents_[id]; }
  [[nodiscard]] std::size_t size() const { return parents_.size(); }

  /// Bytes held by the store's own containers (parts, nodes, parents, tables).
  [[nodiscard]] std::size_t memory_bytes() const;
  /// Bytes of the distinct parts alone.
  [[nodiscard]] std::size_t payload_bytes() const;
  /// The budget every table's index asks before doubling (GrowthBudget).
  void set_budget(GrowthBudget* budget);

 private:
  /// Interned pairs of child ids.
  class PairTable {
   public:
    std::pair<StateId, bool> insert(std::uint64_t pair);
    [[nodiscard]] std::uint64_t pair(StateId id) const { return pairs_[id]; }
    [[nodiscard]] std::size_t memory_bytes() const {
      return pairs_.memory_bytes() + index_.memory_bytes() + recent_.memory_bytes();
    }
    void set_budget(GrowthBudget* budget) { index_.set_budget(budget); }

   private:
    HashIndex index_;
    ChunkedArray<std::uint64_t> pairs_;
    RecentPairs recent_;
  };

  /// Appends the bytes under tree slot `slot`, whose id is `id`, recording the ids met in
  /// base_ids_.
  void append(std::size_t slot, StateId id, std::vector<std::uint8_t>& out);

  TreeLayout layout_;
  std::vector<ByteTable> leaves_;
  std::vector<PairTable> nodes_;  ///< As layout_.nodes.
  ChunkedArray<Parent> parents_;
  std::vector<StateId> ids_;  ///< Scratch: the ids of one insert, by tree slot.
  // The base (the state `read` last): its bytes, where its parts end, and its leaf and node
  // ids, by tree slot.
  std::vector<std::uint8_t> base_bytes_;
  std::vector<std::uint32_t> base_ends_;
  std::vector<StateId> base_ids_;
};

}  // namespace sortcheck::checker
