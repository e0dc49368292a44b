#pragma once
/// The counterexample race (CheckOptions::race_seconds): the exact breadth-first search,
/// and beside it for a while one depth-first worker over a bitstate set.
///
/// A breadth-first search gives the shortest counterexample but may need the whole space
/// to reach its depth; a depth-first search often finds a long one at once (on a five-agent
/// scenario, 0.7 s against no verdict in 300 s). So the parallel search lends one of its
/// threads to a depth-first worker for the first `race_seconds`:
///
/// - The worker's first run takes successors in the order `--search dfs` does; later runs,
///   if the first one ends having found nothing, shuffle them (a swarm of one).
/// - A counterexample it finds is replayed and judged again here, so a wrong one is an
///   internal error, never a verdict. It then goes on, for as long again as the first one
///   took (at least `min_grace`), looking for shorter ones: depth-bounded runs, each below
///   the best length so far (Holzmann's iterative shortening in SPIN, `-i`). When that
///   grace has passed it cancels the breadth-first search.
/// - The breadth-first search still decides: if it finds a counterexample first, or during
///   the grace, that one is reported (the shortest, as always); if it completes, its
///   verdict stands, and a completed `holds` beside a confirmed counterexample is an
///   internal error. Cut by the grace or by a bound, the worker's counterexample is
///   reported as violated, marked as found by the depth-first worker and not the shortest.
///
/// Every violation the worker reports is real: its path is replayed. What it misses (the
/// bitstate set may take a new state for an old one) costs nothing: the exact search
/// still runs.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <exception>
#include <mutex>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "checker/approximate_explorer.hpp"
#include "checker/approximate_store.hpp"
#include "checker/explorer.hpp"
#include "checker/path.hpp"
#include "checker/random.hpp"

namespace sortcheck::checker::detail {

/// The race's worker: its bit array (2^27 bits, 16 MiB: a side search; fewer if
/// `CheckOptions::bitstate_log2_bits` says so, as small tests do) and the shortest grace.
inline constexpr unsigned race_log2_bits = 27;
inline constexpr double min_grace_seconds = 1.0;

/// Whether `path` replays on `model` to a state that fails `p` (at a terminal state, for a
/// property judged there). Throws std::logic_error saying why not.
template <StorableSystem M>
void confirm_counterexample(const M& model, std::span<const Property<M>> properties,
                            const CheckResult& found) {
  std::string why;
  const auto path = replay_indices(model, found.path, &why);
  if (!path)
    throw std::logic_error("the race's depth-first counterexample does not replay: " + why);
  const Judge<M> judge(model, properties);
  const auto& last = path->states.back();
  const Property<M>* failed = judge.first_failing(last, Expectation::Always);
  if (failed == nullptr) failed = judge.failing_at_terminal(last);
  if (failed == nullptr || failed->name != found.property)
    throw std::logic_error(
        "the race's depth-first counterexample does not end in a state that "
        "violates " +
        found.property);
}

template <StorableSystem M>
CheckResult explore_racing(const M& model, std::span<const Property<M>> properties,
                           const CheckOptions& options) {
  const auto start = Clock::now();
  std::atomic<bool> cancel{false};
  std::atomic<unsigned> lent{1};
  std::atomic<bool> bfs_over{false};  // The worker's runs stop (Stop::Cancelled).

  // The worker's deadline: the race's end, or the user's time limit if sooner.
  const auto at = [&](Clock::time_point origin, double seconds) {
    return origin +
           std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  };
  auto race_end = at(start, options.race_seconds);
  if (options.time_limit_seconds > 0)
    race_end =
        std::min(race_end, at(options.time_origin.value_or(start), options.time_limit_seconds));

  Race race;
  std::optional<CheckResult> best;  // The worker's shortest confirmed counterexample.
  std::exception_ptr worker_error;

  // One depth-first run until `deadline`, at most `max_depth` deep, the `seed`th.
  const auto run = [&](Clock::time_point deadline, std::uint64_t seed, std::uint32_t max_depth) {
    CheckOptions o = options;
    o.store = StoreKind::Bitstate;
    o.order = SearchOrder::Dfs;
    o.threads = 1;
    o.progress = nullptr;
    o.graph = nullptr;
    o.race_seconds = 0;
    o.cancel = &bfs_over;
    o.time_origin = start;
    o.time_limit_seconds = std::max(1e-3, std::chrono::duration<double>(deadline - start).count());
    BitstateSet visited(std::min(race_log2_bits, options.bitstate_log2_bits), options.seed + seed);
    std::optional<Random> order;  // Odd runs shuffle; even ones keep `--search dfs`'s order.
    if (seed % 2 == 1) order.emplace(options.seed + seed);
    Progress silent(nullptr, start);
    CheckResult r;
    approximate_dfs(model, properties, o, visited, order ? &*order : nullptr, nullptr, start,
                    silent, r, max_depth, /*last_first=*/!order);
    ++race.worker_runs;
    race.worker_states += r.stats.states;
    return r;
  };

  const auto work = [&] {
    try {
      std::uint64_t seed = 0;
      // The race: until a counterexample, the race's end, or the breadth-first search's.
      while (Clock::now() < race_end && !bfs_over.load()) {
        CheckResult r = run(race_end, seed++, std::numeric_limits<std::uint32_t>::max());
        if (ended_on_exception(r))
          throw std::runtime_error("the race's depth-first worker: " + r.detail);
        if (r.verdict == Verdict::Violated) {
          confirm_counterexample(model, properties, r);
          best = std::move(r);
          break;
        }
        if (r.stop != Stop::Approximate) break;  // A bound, or the exact search is over.
        if (options.race_worker_first) break;    // Tests: one run.
      }
      if (best) {
        const double found = std::chrono::duration<double>(Clock::now() - start).count();
        race.first_found_seconds = found;
        race.first_steps = best->path.size() - 1;
        // The grace: shorter counterexamples, while the breadth-first search may still
        // find the shortest.
        auto grace_end =
            at(Clock::now(), options.race_worker_first ? 0 : std::max(found, min_grace_seconds));
        if (options.time_limit_seconds > 0)
          grace_end = std::min(grace_end,
                               at(options.time_origin.value_or(start), options.time_limit_seconds));
        seed += seed % 2;  // The first shorter try keeps the order that found the first.
        while (Clock::now() < grace_end && !bfs_over.load() && best->path.size() > 2) {
          // path: the initial state's index, then one action per step.
          const auto steps = static_cast<std::uint32_t>(best->path.size() - 1);
          CheckResult r = run(grace_end, seed++, steps - 2);
          if (ended_on_exception(r))
            throw std::runtime_error("the race's depth-first worker: " + r.detail);
          if (r.verdict == Verdict::Violated && r.path.size() < best->path.size()) {
            confirm_counterexample(model, properties, r);
            best = std::move(r);
          } else if (r.stop != Stop::Approximate) {
            break;  // A bound, or the exact search is over.
          }
        }
        cancel.store(true);
      }
    } catch (...) {
      worker_error = std::current_exception();
      cancel.store(true);
    }
    race.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    lent.store(0);  // The breadth-first search's next level takes its thread back.
  };

  CheckOptions bfs = options;
  bfs.race_seconds = 0;
  bfs.cancel = &cancel;
  bfs.lent_threads = &lent;
  CheckResult result;
  if (options.race_worker_first) {
    work();  // Its first run, then no grace: a counterexample cancels the search at once.
    result = explore_parallel(model, properties, bfs);
  } else {
    std::jthread worker(work);
    result = explore_parallel(model, properties, bfs);
    bfs_over.store(true);
  }  // Joined: `best`, `race` and `worker_error` are the worker's last word.
  race.bfs_depth = result.stats.depth;

  if (worker_error && !ended_on_exception(result)) {
    try {
      std::rethrow_exception(worker_error);
    } catch (...) {
      record_exception(result);
    }
  } else if (result.verdict == Verdict::Violated) {
    race.found_by = Finder::Bfs;
  } else if (best && result.verdict == Verdict::Holds) {
    record_exception_text(result, Stop::InternalError,
                          "the exhaustive search holds, but the race's depth-first worker found "
                          "a counterexample that replays (to " +
                              best->property + ")");
  } else if (best && !ended_on_exception(result)) {
    // Cut by the grace or a bound: the worker's counterexample is the verdict.
    result.verdict = Verdict::Violated;
    result.stop = Stop::None;
    result.property = best->property;
    result.path = std::move(best->path);
    result.cycle_start.reset();
    result.detail.clear();
    race.found_by = Finder::Dfs;
    race.steps = result.path.size() - 1;
  }
  result.race = race;
  return result;
}

}  // namespace sortcheck::checker::detail
