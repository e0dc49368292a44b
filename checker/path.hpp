#pragma once
/// Counterexamples are data (an initial-state index and action indices), rebuilt by
/// re-executing the model and validated step by step before anyone prints them.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "checker/function_ref.hpp"
#include "checker/transition_system.hpp"

namespace sortcheck::checker {

/// A path through the model: `states[0]` is initial, `states[i + 1]` follows from
/// `states[i]` by `actions[i]`.
template <TransitionSystem M>
struct Path {
  std::vector<typename M::State> states;
  std::vector<typename M::Action> actions;
};

/// Rebuilds the path named by `indices` (initial-state index, then action indices).
/// Returns nothing, with `error` set, if an index names no initial state or action, or if
/// `stop`, asked before each step, says stop (a run's time or memory bound).
template <TransitionSystem M>
[[nodiscard]] std::optional<Path<M>> replay_indices(
    const M& model, std::span<const std::uint32_t> indices, std::string* error = nullptr,
    FunctionRef<bool()> stop = [] { return false; }) {
  auto fail = [&](std::string why) -> std::optional<Path<M>> {
    if (error != nullptr) *error = std::move(why);
    return std::nullopt;
  };
  if (indices.empty()) return fail("empty path");
  std::vector<typename M::State> initial;
  model.init_states(initial);
  if (indices[0] >= initial.size()) return fail("no initial state " + std::to_string(indices[0]));
  Path<M> path;
  path.states.push_back(initial[indices[0]]);
  std::vector<typename M::Action> actions;
  for (std::size_t step = 1; step < indices.size(); ++step) {
    if (stop()) return fail("stopped at step " + std::to_string(step));
    actions.clear();
    model.actions(path.states.back(), actions);
    if (indices[step] >= actions.size())
      return fail("step " + std::to_string(step) + ": no action " + std::to_string(indices[step]));
    path.actions.push_back(actions[indices[step]]);
    path.states.push_back(model.next_state(path.states.back(), path.actions.back()));
  }
  return path;
}

}  // namespace sortcheck::checker
