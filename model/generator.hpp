#pragma once
/// Random scenarios as in Lin & Hsu §5: "test cases were randomly generated" with N agents
/// and M objects. The paper does not say how; docs/model.md "Random scenarios" records the
/// choices made here.

#include <optional>
#include <string>
#include <vector>

#include "checker/random.hpp"
#include "model/scenario.hpp"

namespace sortcheck::model {

/// One point of a random family: the area, N, M and how objects are drawn.
struct GenerateSpec {
  std::string name = "random";
  int width = 100;
  int height = 100;
  int agents = 10;
  int objects = 20;
  int need_min = 1;  ///< n_i is uniform in [need_min, min(need_max, N)].
  int need_max = 3;
  std::optional<Cell> to;  ///< Every object's destination; unset: each its own, uniform.
  int inbox_capacity = 0;
  Readings readings;
};

/// N equal rectangles tiling the W x H area: a grid of c columns and r rows with c * r = N,
/// the factor pair whose cells are nearest to square; widths (heights) differ by at most one
/// cell when W (H) is not a multiple of c (r), the wider ones first. A prime N gives strips.
/// Throws std::invalid_argument when no grid fits (c > W or r > H for every pair).
[[nodiscard]] std::vector<Rect> tile_area(int width, int height, int agents);

/// A scenario drawn from `rng`: the tiling above; M objects on distinct cells, uniform over
/// the area (the common destination excluded); each destination uniform over the other
/// cells, or the common one; each n_i uniform in its range. Throws std::invalid_argument
/// when the spec cannot be met.
[[nodiscard]] Scenario generate_scenario(const GenerateSpec& spec, checker::Random& rng);

}  // namespace sortcheck::model
