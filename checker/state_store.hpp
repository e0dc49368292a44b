#pragma once
/// The visited set: full encoded states, never bare fingerprints, so a hash collision can
/// never drop a state. Each state gets a dense id in insertion order, its parent's id and
/// the index of the action that reached it (LTSmin's `parent_ofs`), from which a trace is
/// rebuilt by replay.

#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

namespace sortcheck::checker {

using StateId = std::uint32_t;
inline constexpr StateId no_state = std::numeric_limits<StateId>::max();

/// How a state was first reached: from `parent` by its `action`-th action, or, for an
/// initial state (`parent == no_state`), as the `action`-th initial state.
struct Parent {
  StateId parent = no_state;
  std::uint32_t action = 0;
};

/// An insert-only set of byte strings with dense ids. Open addressing with linear probing
/// over ids; keys are compared byte for byte in the arena.
class StateStore {
 public:
  StateStore();

  /// Inserts `bytes` if absent. Returns its id and whether it was new.
  std::pair<StateId, bool> insert(std::span<const std::uint8_t> bytes, Parent parent);

  [[nodiscard]] std::span<const std::uint8_t> bytes(StateId id) const;
  [[nodiscard]] Parent parent(StateId id) const { return parents_[id]; }
  [[nodiscard]] std::size_t size() const { return parents_.size(); }

  /// Bytes held by the store's own containers (arena, offsets, parents, table).
  [[nodiscard]] std::size_t memory_bytes() const;
  /// Bytes of encoded state data alone (the arena's used part).
  [[nodiscard]] std::size_t payload_bytes() const { return arena_.size(); }

 private:
  void grow();
  [[nodiscard]] bool equal(StateId id, std::span<const std::uint8_t> bytes) const;

  std::vector<std::uint8_t> arena_;
  std::vector<std::uint64_t> offsets_;  // offsets_[id] .. offsets_[id + 1]
  std::vector<Parent> parents_;
  std::vector<StateId> table_;          // slot -> id, or no_state
  std::vector<std::uint32_t> tags_;     // slot -> high hash bits, to skip most compares
  std::size_t mask_ = 0;
};

}  // namespace sortcheck::checker
