#pragma once
/// The compact byte encoding of a world state for the visited store: LEB128 varints, and
/// nothing that the scenario already determines (a searching agent's position is its
/// sweep cell; an object not being carried sits at its origin or its destination).
///
/// The bytes come in `agent_count() + 1` parts: one per agent (its local state, the helps it
/// holds, the messages to it, the sub-fin it has seen), then the objects and flags. An action
/// changes the parts of the agents it touches, so a store can keep each distinct part once.

#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

#include "model/scenario.hpp"
#include "model/world_state.hpp"

namespace sortcheck::model {

/// Appends the bytes of `s` to `out`. With `part_ends` (agent_count() + 1 entries), entry k
/// gets the offset, from where the encoding starts in `out`, at which part k ends.
void encode_world_state(const World& world, const WorldState& s, std::vector<std::uint8_t>& out,
                        std::uint32_t* part_ends = nullptr);
/// Bytes that are no encoding of a state of `world` (decode_world_state()).
struct MalformedState : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Decodes into `s`, reusing its storage. Bounds-checked (it never reads past `bytes`) and
/// range-checked against `world` (phases, cells, sweep indices, agent and object ids, the
/// order of held helps and messages): throws MalformedState on bytes no state encodes to.
/// The checks are comparisons, cheap enough for the search's store.
void decode_world_state(const World& world, std::span<const std::uint8_t> bytes, WorldState& s);
/// decode_world_state for bytes encode_world_state wrote for `world` (a store's own), without
/// the checks: what it does with any other bytes is undefined.
void decode_stored_world_state(const World& world, std::span<const std::uint8_t> bytes,
                               WorldState& s);

}  // namespace sortcheck::model
