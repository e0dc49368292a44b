#pragma once
/// The bounded area: a grid of cells, Manhattan distance, one cell per time unit
/// (protocol.md §1).

#include <compare>
#include <cstdint>
#include <cstdlib>

namespace sortcheck::model {

struct Cell {
  std::int32_t x = 0;
  std::int32_t y = 0;
  friend constexpr auto operator<=>(const Cell&, const Cell&) = default;
};

/// An inclusive rectangle [x0, x1] x [y0, y1].
struct Rect {
  std::int32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  [[nodiscard]] constexpr bool contains(Cell c) const {
    return x0 <= c.x && c.x <= x1 && y0 <= c.y && c.y <= y1;
  }
  [[nodiscard]] constexpr std::int32_t cells() const { return (x1 - x0 + 1) * (y1 - y0 + 1); }
  friend constexpr bool operator==(const Rect&, const Rect&) = default;
};

[[nodiscard]] constexpr std::int32_t distance(Cell a, Cell b) {
  return std::abs(a.x - b.x) + std::abs(a.y - b.y);
}

/// One cell toward `to`: along x first, then y (the route is a modelling choice,
/// docs/model.md "Routes").
[[nodiscard]] constexpr Cell step_toward(Cell from, Cell to) {
  if (from.x != to.x) return {from.x + (to.x > from.x ? 1 : -1), from.y};
  if (from.y != to.y) return {from.x, from.y + (to.y > from.y ? 1 : -1)};
  return from;
}

}  // namespace sortcheck::model
