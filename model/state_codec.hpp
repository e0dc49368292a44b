#pragma once
/// The compact byte encoding of a world state for the visited store: LEB128 varints, and
/// nothing that the scenario already determines (a searching agent's position is its
/// sweep cell; an object not being carried sits at its origin or its destination).

#include <cstdint>
#include <span>
#include <vector>

#include "model/scenario.hpp"
#include "model/world_state.hpp"

namespace sortcheck::model {

void encode_world_state(const World& world, const WorldState& s, std::vector<std::uint8_t>& out);
/// Decodes into `s`, reusing its storage.
void decode_world_state(const World& world, std::span<const std::uint8_t> bytes, WorldState& s);

}  // namespace sortcheck::model
