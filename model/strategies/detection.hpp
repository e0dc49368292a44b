#pragma once
/// `detection`: the cooperation strategies of Lin & Hsu §3 unchanged, plus deadlock
/// detection (§4.1), its waiting scheme (model/strategies/detection.cpp): a waiting agent declares
/// deadlock after 2(N-1)MTT time units (Theorem 1), or with the probe variant when an
/// is-blocked broadcast every 2MTT draws no not-blocked; the waiting agents then exchange
/// blocked messages and the lower-priority ones help the finder of the highest-priority
/// object (§3 strategy 5, §4.2's object priority). docs/model.md "Deadlock detection".

#include "model/strategies/base.hpp"

namespace sortcheck::model {

/// The timeout or probes, the blocked round and the recovery (Lin & Hsu §4.1, §3 strategy 5).
extern const WaitingScheme detection_scheme;

struct Detection : Base {
  static constexpr std::string_view name = "detection";
  static constexpr std::string_view summary =
      "Lin & Hsu §4.1: base strategies; a waiting agent detects deadlock by timeout "
      "2(N-1)MTT (or is-blocked probes), then lower-priority agents help the highest";
  static constexpr DeadlockHandling handling = DeadlockHandling::Detection;
  static constexpr const WaitingScheme* scheme = &detection_scheme;
};
static_assert(StrategySet<Detection>);

}  // namespace sortcheck::model
