#include "tests/differential/small_scenarios.hpp"

#include <algorithm>
#include <numeric>
#include <utility>
#include <vector>

#include "config/scenario_file.hpp"

namespace sortcheck::differential {

namespace {

using model::Cell;
using model::Rect;

/// Splits `r` into `parts` rectangles by one random cut and recursion; requires
/// 1 <= parts <= r.cells().
void cut(const Rect& r, int parts, checker::Random& rng, std::vector<Rect>& out) {
  if (parts == 1) {
    out.push_back(r);
    return;
  }
  struct Cut {
    Rect a, b;
  };
  std::vector<Cut> cuts;  // Every straight cut across r.
  for (int x = r.x0; x < r.x1; ++x)
    cuts.push_back({{r.x0, r.y0, x, r.y1}, {x + 1, r.y0, r.x1, r.y1}});
  for (int y = r.y0; y < r.y1; ++y)
    cuts.push_back({{r.x0, r.y0, r.x1, y}, {r.x0, y + 1, r.x1, r.y1}});
  // Any cut can share the parts out: a + b = r.cells() >= parts.
  const Cut& c = cuts[rng.below(cuts.size())];
  const int lo = std::max(1, parts - c.b.cells()), hi = std::min(parts - 1, c.a.cells());
  const int left = static_cast<int>(rng.between(lo, hi));
  cut(c.a, left, rng, out);
  cut(c.b, parts - left, rng, out);
}

}  // namespace

model::Scenario small_scenario(std::uint64_t seed, std::uint64_t index) {
  checker::Random rng(seed, index);
  model::Scenario s;
  s.name = "diff-" + std::to_string(seed) + "-" + std::to_string(index);
  s.width = static_cast<int>(rng.between(2, 4));
  s.height = static_cast<int>(rng.between(2, 3));
  const int cells = s.width * s.height;
  // Two agents give spaces of hundreds of states (and the cheap half of the test), three of
  // thousands to some 10^5, four
  // (every W x H here) above 2 * 10^5 unreduced and near 10^5 reduced with one object.
  const std::uint64_t draw = rng.below(20);
  const int agents = draw < 10 ? 2 : draw < 19 ? 3 : 4;
  cut({0, 0, s.width - 1, s.height - 1}, agents, rng, s.subareas);
  const int objects = agents == 4 ? 1 : static_cast<int>(rng.between(1, 3));
  // Distinct cells: the first M of a shuffle, the common destination (if any) left out.
  std::vector<int> order(static_cast<std::size_t>(cells));
  std::iota(order.begin(), order.end(), 0);
  const bool common = rng.chance(1, 2);
  const int to = static_cast<int>(rng.below(static_cast<std::uint64_t>(cells)));
  if (common) std::swap(order[static_cast<std::size_t>(to)], order.back());
  const int free_cells = cells - (common ? 1 : 0);
  auto cell = [&](int i) { return Cell{i % s.width, i / s.width}; };
  for (int i = 0; i < objects; ++i) {
    const auto j = static_cast<std::size_t>(rng.between(i, free_cells - 1));
    std::swap(order[static_cast<std::size_t>(i)], order[j]);
    const int at = order[static_cast<std::size_t>(i)];
    int dest = to;
    if (!common) {  // Uniform over the other cells.
      dest = static_cast<int>(rng.below(static_cast<std::uint64_t>(cells - 1)));
      if (dest >= at) ++dest;
    }
    s.objects.push_back({cell(at), cell(dest), static_cast<int>(rng.between(1, agents))});
  }
  return s;
}

std::string scenario_file(const model::Scenario& s, std::uint64_t seed, std::uint64_t index) {
  return config::scenario_toml(s, "differential test: SORTCHECK_DIFF_SEED=" + std::to_string(seed) +
                                      ", scenario " + std::to_string(index));
}

}  // namespace sortcheck::differential
