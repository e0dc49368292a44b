#include "model/strategies/strategy_set.hpp"

#include <algorithm>
#include <numeric>

namespace sortcheck::model {

namespace {

/// Appends to `out` every `k`-subset of `pool` joined to `base`.
void combinations(const std::vector<std::uint16_t>& pool, std::size_t k, std::size_t from,
                  std::vector<std::uint16_t>& chosen,
                  std::vector<std::vector<std::uint16_t>>& out) {
  if (chosen.size() == k) {
    out.push_back(chosen);
    return;
  }
  for (std::size_t i = from; i + (k - chosen.size()) <= pool.size(); ++i) {
    chosen.push_back(pool[i]);
    combinations(pool, k, i + 1, chosen, out);
    chosen.pop_back();
  }
}

}  // namespace

std::vector<std::vector<std::uint16_t>> nearest_sets(std::span<const Offer> offers, int slots) {
  return preferred_sets(offers, slots, [](const Offer& o) { return o.distance; });
}

std::vector<std::vector<std::uint16_t>> preferred_sets(std::span<const Offer> offers, int slots,
                                                       int (*rank)(const Offer&)) {
  std::vector<std::uint16_t> order(offers.size());
  std::iota(order.begin(), order.end(), std::uint16_t{0});
  if (static_cast<int>(offers.size()) <= slots) return {order};
  if (slots <= 0) return {{}};
  std::stable_sort(order.begin(), order.end(), [&](std::uint16_t a, std::uint16_t b) {
    return rank(offers[a]) < rank(offers[b]);
  });
  const int cutoff = rank(offers[order[static_cast<std::size_t>(slots - 1)]]);
  std::vector<std::uint16_t> sure, tied;
  for (const std::uint16_t i : order) {
    if (rank(offers[i]) < cutoff)
      sure.push_back(i);
    else if (rank(offers[i]) == cutoff)
      tied.push_back(i);
  }
  std::vector<std::vector<std::uint16_t>> tails, sets;
  std::vector<std::uint16_t> chosen;
  combinations(tied, static_cast<std::size_t>(slots) - sure.size(), 0, chosen, tails);
  for (auto& tail : tails) {
    std::vector<std::uint16_t> set = sure;
    set.insert(set.end(), tail.begin(), tail.end());
    std::sort(set.begin(), set.end());
    sets.push_back(std::move(set));
  }
  return sets;
}

}  // namespace sortcheck::model
