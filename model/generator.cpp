#include "model/generator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace sortcheck::model {

namespace {

/// Splits [0, length) into `parts` runs whose lengths differ by at most one, longer first.
[[nodiscard]] std::vector<std::pair<int, int>> split(int length, int parts) {
  std::vector<std::pair<int, int>> out;
  const int base = length / parts, longer = length % parts;
  for (int i = 0, start = 0; i < parts; ++i) {
    const int size = base + (i < longer ? 1 : 0);
    out.emplace_back(start, start + size - 1);
    start += size;
  }
  return out;
}

}  // namespace

std::vector<Rect> tile_area(int width, int height, int agents) {
  if (agents < 1 || width < 1 || height < 1)
    throw std::invalid_argument("a random scenario needs an area and at least one agent");
  int best_c = 0;
  double best = 0;
  for (int c = 1; c <= agents; ++c) {
    if (agents % c != 0) continue;
    const int r = agents / c;
    if (c > width || r > height) continue;
    // How far a subarea is from square, as a ratio of its sides.
    const double skew =
        std::abs(std::log((static_cast<double>(width) / c) / (static_cast<double>(height) / r)));
    if (best_c == 0 || skew < best) {
      best_c = c;
      best = skew;
    }
  }
  if (best_c == 0)
    throw std::invalid_argument(fmt::format(
        "{} agents cannot tile a {} x {} area in a grid of equal subareas", agents, width, height));
  std::vector<Rect> out;
  // Row by row, so agent ids read like the paper's figures: r1 top left.
  for (const auto& [y0, y1] : split(height, agents / best_c))
    for (const auto& [x0, x1] : split(width, best_c)) out.push_back({x0, y0, x1, y1});
  return out;
}

Scenario generate_scenario(const GenerateSpec& spec, checker::Random& rng) {
  Scenario s;
  s.name = spec.name;
  s.width = spec.width;
  s.height = spec.height;
  s.subareas = tile_area(spec.width, spec.height, spec.agents);
  s.inbox_capacity = spec.inbox_capacity;
  s.readings = spec.readings;
  const int cells = spec.width * spec.height;
  const int free_cells = cells - (spec.to ? 1 : 0);
  if (spec.objects < 0 || spec.objects > free_cells)
    throw std::invalid_argument(
        fmt::format("{} objects do not fit on the {} free cells", spec.objects, free_cells));
  if (cells < 2 && !spec.to && spec.objects > 0)
    throw std::invalid_argument("an object needs a destination other than its own cell");
  const int need_max = std::min(spec.need_max, spec.agents);
  if (spec.need_min < 1 || spec.need_min > need_max)
    throw std::invalid_argument(
        fmt::format("agents_needed [{}, {}] leaves no n_i between 1 and N = {}", spec.need_min,
                    spec.need_max, spec.agents));
  // Distinct cells, uniform: the first M of a partial Fisher-Yates shuffle.
  std::vector<int> order(static_cast<std::size_t>(cells));
  std::iota(order.begin(), order.end(), 0);
  if (spec.to) {
    const int common = spec.to->y * spec.width + spec.to->x;
    std::swap(order[static_cast<std::size_t>(common)], order.back());
  }
  for (int i = 0; i < spec.objects; ++i) {
    const auto j = static_cast<std::size_t>(rng.between(i, free_cells - 1));
    std::swap(order[static_cast<std::size_t>(i)], order[j]);
    const int at = order[static_cast<std::size_t>(i)];
    const Cell cell{at % spec.width, at / spec.width};
    Cell to;
    if (spec.to) {
      to = *spec.to;
    } else {  // Uniform over the other cells.
      int d = static_cast<int>(rng.below(static_cast<std::uint64_t>(cells - 1)));
      if (d >= at) ++d;
      to = {d % spec.width, d / spec.width};
    }
    s.objects.push_back({cell, to, static_cast<int>(rng.between(spec.need_min, need_max))});
  }
  return s;
}

}  // namespace sortcheck::model
