#pragma once
/// `feasible`: deadlock avoidance by feasible sequences (Lin & Hsu §4.3).

#include "model/strategies/base.hpp"

namespace sortcheck::model {

struct Feasible : Base {  // select-partner as base (§4.3 changes only select-help).
  static constexpr std::string_view name = "feasible";
  static constexpr std::string_view summary =
      "Lin & Hsu §4.3: select-help by find-feasible-sequence and load-balancing; finders "
      "leave WAITING when no feasible sequence exists";
  static constexpr DeadlockHandling handling = DeadlockHandling::Avoidance;

  /// Lin & Hsu §4.3: as base, and a waiting finder may leave to help when L has no
  /// feasible sequence (select_help decides).
  static bool when_help(const LocalView& me) {
    return Base::when_help(me) || (me.phase == Phase::Waiting && me.finder);
  }

  /// Lin & Hsu §4.3, the modified select-help (steps 1-3) for an agent of F, and the
  /// modified behaviour of a waiting agent of G. L is what the agent knows: the requests it
  /// holds, plus its own object if it is a waiting finder (docs/model.md "Feasible").
  static HelpChoice select_help(const LocalView& me, std::span<const HelpRequest> requests);
};
static_assert(StrategySet<Feasible>);

}  // namespace sortcheck::model
