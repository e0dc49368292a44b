#pragma once
/// Random runs that check properties along the way (cf. SPIN's random simulation, TLC's
/// `-simulate`, Stateright's simulation checker): for models too large to explore, one
/// seeded run at a time. A run proves nothing about the runs it did not take: a violation
/// is real (and replays), the absence of one is only evidence.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "checker/property.hpp"
#include "checker/random.hpp"
#include "checker/search_core.hpp"
#include "checker/transition_system.hpp"

namespace sortcheck::checker {

/// Optional model operation for random runs: `random_step(s, rng, a)` takes one enabled
/// action of `s` in place, every choice inside it drawn from `rng`, writes the action taken
/// (with its resolved choices, so `next_state` reproduces it) to `a`, and returns true;
/// or returns false, leaving `s` as it was, when `s` has no successor.
template <class M>
concept HasSampling = TransitionSystem<M> &&
    requires(const M& m, typename M::State& s, Random& rng, typename M::Action& a) {
  { m.random_step(s, rng, a) } -> std::convertible_to<bool>;
};

enum class RunEnd {
  Finished,  ///< A valid end (the task is finished).
  Stuck,     ///< An unfinished state whose only successor is itself, or none.
  Violated,  ///< A property failed; `RunResult::property` names it.
  Cut,       ///< `max_steps` reached first: no verdict on this run's end.
};

[[nodiscard]] constexpr const char* run_end_name(RunEnd e) {
  switch (e) {
    case RunEnd::Finished: return "finished";
    case RunEnd::Stuck: return "stuck";
    case RunEnd::Violated: return "violated";
    case RunEnd::Cut: return "cut";
  }
  return "?";
}

template <TransitionSystem M>
struct RunResult {
  RunEnd end = RunEnd::Cut;
  std::string property;       ///< The violated property's name (Violated only).
  std::uint32_t initial = 0;  ///< Index of the initial state in `init_states`.
  /// The run's actions from that state, each with its choices: `replay_indices`-free
  /// replay by `next_state`.
  std::vector<typename M::Action> actions;
};

struct RunOptions {
  std::uint64_t max_steps = 0;  ///< 0: no bound (a livelocked run then never ends).
  /// Successors examined to tell a stuck state from one where the draw happened to loop.
  std::size_t stuck_probe_limit = 4096;
};

/// One random run of `m`, checking `properties` in every state it reaches: `Always` ones in
/// each state, `AtTerminal` ones where it gets stuck (`Terminates` cannot be judged on one
/// run and is skipped). `step(state, rng, action)` takes one step as `M::random_step` does
/// (the caller may count what it sees); `observe(state)` sees every state of the run,
/// initial one included.
template <TransitionSystem M, class Step, class Observe>
[[nodiscard]] RunResult<M> random_run(const M& m, std::span<const Property<M>> properties,
                                      const RunOptions& options, Random& rng, Step&& step,
                                      Observe&& observe) {
  RunResult<M> run;
  std::vector<typename M::State> initial;
  m.init_states(initial);
  run.initial = initial.size() > 1 ? static_cast<std::uint32_t>(rng.below(initial.size())) : 0;
  typename M::State s = std::move(initial[run.initial]);
  typename M::State before;
  const Judge<M> judge(m, properties);
  auto violated = [&](const Property<M>* p) {
    if (p == nullptr) return false;
    run.property = std::string(p->name);
    run.end = RunEnd::Violated;
    return true;
  };
  auto at_end = [&] {
    if (m.is_valid_end(s))
      run.end = RunEnd::Finished;
    else if (!violated(judge.failing_at_terminal(s)))
      run.end = RunEnd::Stuck;
  };
  for (std::uint64_t n = 0;; ++n) {
    observe(s);
    if (violated(judge.first_failing(s, Expectation::Always))) return run;
    if (m.is_valid_end(s)) {
      run.end = RunEnd::Finished;
      return run;
    }
    if (options.max_steps != 0 && n >= options.max_steps) {
      run.end = RunEnd::Cut;
      return run;
    }
    before = s;
    typename M::Action a;
    if (!step(s, rng, a)) {
      at_end();
      return run;
    }
    // The draw looped: is there a way out at all?
    if (s == before && only_self_loops(m, s, options.stuck_probe_limit)) {
      at_end();
      return run;
    }
    run.actions.push_back(std::move(a));
  }
}

}  // namespace sortcheck::checker
