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
#include <span>
#include <utility>
#include <vector>

#include "checker/chunked_array.hpp"
#include "checker/state_store.hpp"

namespace sortcheck::checker {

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
  /// A child: a node's index (>= 0) or leaf k as -(k + 1).
  using Ref = int;
  /// Interned pairs of child ids.
  class PairTable {
   public:
    std::pair<StateId, bool> insert(std::uint64_t pair);
    [[nodiscard]] std::uint64_t pair(StateId id) const { return pairs_[id]; }
    [[nodiscard]] std::size_t memory_bytes() const {
      return pairs_.memory_bytes() + index_.memory_bytes();
    }
    void set_budget(GrowthBudget* budget) { index_.set_budget(budget); }

   private:
    HashIndex index_;
    ChunkedArray<std::uint64_t> pairs_;
  };
  struct Node {
    Ref left = 0, right = 0;
    std::size_t left_slot = 0, right_slot = 0;  ///< slot_of(left), slot_of(right).
    PairTable table;
  };

  /// Builds the balanced tree over leaves [lo, hi); returns its root.
  Ref build(std::size_t lo, std::size_t hi);
  /// Appends the bytes under `ref`, whose id is `id`, recording the ids met in base_ids_.
  void append(Ref ref, StateId id, std::vector<std::uint8_t>& out);
  /// Where `ref`'s id lies in ids_ and base_ids_: leaves first, then nodes.
  [[nodiscard]] std::size_t slot_of(Ref ref) const {
    return ref < 0 ? static_cast<std::size_t>(-ref - 1)
                   : leaves_.size() + static_cast<std::size_t>(ref);
  }

  std::vector<ByteTable> leaves_;
  std::vector<Node> nodes_;  ///< Children before parents; the root last.
  ChunkedArray<Parent> parents_;
  std::vector<StateId> ids_;  ///< Scratch: the leaf ids, then the node ids, of one insert.
  // The base (the state `read` last): its bytes, where its parts end, and its leaf and node
  // ids, laid out as ids_.
  std::vector<std::uint8_t> base_bytes_;
  std::vector<std::uint32_t> base_ends_;
  std::vector<StateId> base_ids_;
};

}  // namespace sortcheck::checker
