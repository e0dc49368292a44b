#pragma once
/// Small random scenarios for the differential test (docs/reduction.md "Differential test"):
/// areas of 2x2 to 4x3 cells, so that most unreduced async searches finish in well under a
/// second. model::generate_scenario tiles the area in equal subareas, which 3 agents on 2x2
/// cannot; these subareas are random guillotine cuts instead (strips, quadrants, an L of
/// rectangles), each of at least one cell.

#include <cstdint>
#include <string>

#include "checker/random.hpp"
#include "model/scenario.hpp"

namespace sortcheck::differential {

/// Scenario `index` of the family seeded with `seed`: W in [2, 4], H in [2, 3], N agents
/// (2, 3 or 4 with chances 10, 9 and 1 in 20), M objects on distinct cells (1 to 3; one
/// when N = 4, whose space is large already), each n_i uniform in [1, N]; the
/// destinations all one cell (half the scenarios, as in the paper's examples) or each its
/// own. The same (seed, index) gives the same scenario whatever the count drawn.
[[nodiscard]] model::Scenario small_scenario(std::uint64_t seed, std::uint64_t index);

/// The scenario as the TOML file that reproduces it, with a comment naming its origin.
[[nodiscard]] std::string scenario_file(const model::Scenario& s, std::uint64_t seed,
                                        std::uint64_t index);

}  // namespace sortcheck::differential
