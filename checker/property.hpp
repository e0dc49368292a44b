#pragma once
/// Properties are data: a name, a citation, a kind and a predicate over a state.

#include <cstdint>
#include <string_view>

#include "checker/transition_system.hpp"

namespace sortcheck::checker {

/// When a property's predicate is evaluated.
enum class Expectation {
  Always,      ///< In every reachable state (a safety invariant).
  AtTerminal,  ///< In every reachable terminal state that is not a valid end.
  /// Of the whole graph: from every reachable state a valid end is reachable, and no cycle
  /// avoids the valid ends (termination). `holds` is unused.
  Terminates,
};

/// A named, cited, captureless predicate. `holds` returning false is a violation.
template <TransitionSystem M>
struct Property {
  std::string_view name;  ///< Stable id used by the CLI, tests and reports.
  std::string_view cite;  ///< Where the claim comes from, e.g. "Lin & Hsu §4".
  Expectation expectation = Expectation::Always;
  bool (*holds)(const M&, const typename M::State&) = nullptr;
  /// What the predicate reads, in the model's own terms (a bit mask the checker passes to
  /// the model's reduction untouched); all bits set means "anything", which no reduction
  /// can keep invisible.
  std::uint32_t reads = ~std::uint32_t{0};
};

}  // namespace sortcheck::checker
