#pragma once
/// `base`: the cooperation strategies of Lin & Hsu §3, with no deadlock handling. Known to
/// deadlock on the paper's §4 example.

#include "model/strategies/strategy_set.hpp"

namespace sortcheck::model {

struct Base {
  static constexpr std::string_view name = "base";
  static constexpr std::string_view summary =
      "Lin & Hsu §3: nearest requester, nearest partners, no deadlock handling";
  static constexpr DeadlockHandling handling = DeadlockHandling::None;

  /// Lin & Hsu §3, strategy 1: help only from SEARCHING, (I-)RETURNING or IDLE.
  static bool when_help(const LocalView& me) {
    return me.phase == Phase::Searching || me.phase == Phase::Returning ||
           me.phase == Phase::IReturning || me.phase == Phase::Idle;
  }

  /// Lin & Hsu §3, strategy 2: the nearest requester; ties are all explored.
  static HelpChoice select_help(const LocalView&, std::span<const HelpRequest> requests) {
    return {argmin_all(requests, [](const HelpRequest& r) { return r.distance; }), "nearest"};
  }

  /// Lin & Hsu §3, strategies 3 and 4: the n-1 nearest will-help agents; ties at the
  /// cut-off are all explored.
  static PartnerChoice select_partners(const LocalView&, std::span<const Offer> offers, int slots) {
    return {nearest_sets(offers, slots), "nearest"};
  }
};
static_assert(StrategySet<Base>);

}  // namespace sortcheck::model
