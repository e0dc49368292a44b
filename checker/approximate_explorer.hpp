#pragma once
/// The approximate searches (`CheckOptions::store` other than `Exact`): a depth-first
/// search over a visited set of hashes (checker/approximate_store.hpp), and a swarm of
/// them (`CheckOptions::swarm`, after Holzmann, Joshi and Groce, "Swarm verification").
///
/// The visited set may take a new state for one seen before, so part of the space may be
/// missed: a search that finds nothing ends `Incomplete` with its omission estimate, never
/// `Holds`. A violation found is real: its path is on the stack, and `check` replays it.
///
/// The stack holds, per level, the state's encoding and the successors it found new, each
/// with its action code; the path to the top is the codes along the stack. Properties are
/// judged as by the exact search: `Always` on every new state, `AtTerminal` on states with
/// no successor but themselves. Partial-order reduction keeps a stubborn set only when
/// every successor is new (the depth-first cycle proviso of checker/explorer.hpp); a state
/// wrongly taken for seen only makes a set fail it, which expands in full.

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <limits>
#include <numeric>
#include <optional>
#include <span>
#include <thread>
#include <vector>

#include "checker/approximate_store.hpp"
#include "checker/explorer.hpp"
#include "checker/random.hpp"

namespace sortcheck::checker::detail {

/// One level of the depth-first stack.
struct DfsFrame {
  std::uint32_t code = 0;           ///< The action that reached this state from the one below.
  std::vector<std::uint8_t> bytes;  ///< This state's encoding.
  std::vector<std::uint8_t> pool;   ///< The new successors' encodings, back to back.
  struct Child {
    std::uint32_t code, offset, size;
  };
  std::vector<Child> children;  ///< The new successors, in the order they are entered.
  std::size_t next = 0;         ///< The next child to enter.
};

/// What one approximate depth-first search shares with the others of a swarm.
struct SwarmShared {
  std::atomic<bool> stop{false};  ///< A violation or a bound: every worker stops.
  CoverageBits* coverage = nullptr;
};

/// One depth-first search over `visited`. `order` (if set) shuffles each state's new
/// successors before they are entered, else `last_first` reverses them (the order the exact
/// search's stack takes them in); states deeper than `max_depth` are judged but not
/// expanded. The race (checker/race.hpp) uses both. Fills `result` (verdict, path, stats).
template <StorableSystem M, class Visited>
void approximate_dfs(const M& model, std::span<const Property<M>> properties,
                     const CheckOptions& options, Visited& visited, Random* order,
                     SwarmShared* shared, Clock::time_point start, Progress& progress,
                     CheckResult& result,
                     std::uint32_t max_depth = std::numeric_limits<std::uint32_t>::max(),
                     bool last_first = false) {
  using State = typename M::State;
  const Judge<M> judge(model, properties);
  const StateBound state_bound(options.max_states);
  const ReductionLayer<M> layer(model, options, judge.reads());
  result.stats.reduced = layer.active();
  Bounds bounds(options, start);
  std::vector<DfsFrame> stack;  // Frames above `depth` are kept for their storage.
  std::size_t height = 0;
  std::vector<std::pair<StateId, std::uint32_t>> arcs;
  std::vector<std::uint8_t> bytes;
  State s;

  // The path to the state on top of the stack, and one action further if `code` is given.
  const auto path_with = [&](std::optional<std::uint32_t> code) {
    std::vector<std::uint32_t> path;
    for (std::size_t k = 1; k < height; ++k) path.push_back(stack[k].code);  // [0]: the root.
    if (code) path.push_back(*code);
    return layer.full_path(std::move(path));
  };
  const auto stop_all = [&] {
    if (shared != nullptr) shared->stop.store(true, std::memory_order_relaxed);
  };
  const Property<M>* failed = nullptr;
  std::vector<std::uint32_t> failed_path;
  // A state taken for new, reached from the top of the stack (or an initial state) by
  // `code`: counted, judged, and kept as a child of `into`.
  const auto admit = [&](const State& next, std::uint32_t code, DfsFrame& into) {
    const std::uint64_t h = hash_bytes(bytes);
    if (!visited.insert(h)) return false;
    ++result.stats.states;
    if (shared != nullptr && shared->coverage != nullptr) shared->coverage->add(h);
    if ((failed = judge.first_failing(next, Expectation::Always)) != nullptr) {
      failed_path = path_with(code);
      // Frame k holds a state of depth k - 1; this one is a child of the top.
      result.stats.depth = std::max(result.stats.depth, static_cast<std::uint32_t>(height - 1));
      return true;
    }
    into.children.push_back({code, static_cast<std::uint32_t>(into.pool.size()),
                             static_cast<std::uint32_t>(bytes.size())});
    into.pool.insert(into.pool.end(), bytes.begin(), bytes.end());
    return true;
  };
  const auto stopped = [&] {
    if (failed != nullptr || result.stop != Stop::None) return true;
    if constexpr (requires { visited.full(); }) {
      if (visited.full()) {
        result.stop = Stop::MemoryLimit;  // The table cannot grow within it.
        return true;
      }
    }
    if (state_bound.passed(result.stats.states + 1)) {  // One more would pass it.
      result.stop = Stop::MaxStates;
      return true;
    }
    if (shared != nullptr && shared->stop.load(std::memory_order_relaxed)) {
      result.stop = Stop::Stopped;  // Another worker's violation or bound.
      return true;
    }
    return false;
  };
  const auto push = [&]() -> DfsFrame& {
    if (stack.size() == height) stack.emplace_back();
    DfsFrame& f = stack[height++];
    f.pool.clear();
    f.children.clear();
    f.next = 0;
    return f;
  };

  // An exception (the model's, or bad_alloc) ends the search through record_exception(),
  // the path leading to the state on top of the stack, the one being expanded.
  try {
    // A root below the initial states: its children are they, by index.
    {
      DfsFrame& root = push();
      std::vector<State> initial;
      model.init_states(initial);
      for (std::uint32_t i = 0; i < initial.size() && !stopped(); ++i) {
        encode_state(model, initial[i], bytes);
        admit(initial[i], i, root);  // Its path is [i], the initial state's index.
      }
      if (last_first) std::reverse(root.children.begin(), root.children.end());
    }
    while (height > 0 && !stopped()) {
      const auto now = Clock::now();
      progress.maybe_print(now, result.stats.states, static_cast<std::uint32_t>(height),
                           stack[height - 1].children.size() - stack[height - 1].next);
      if (const Bound b = bounds.passed(now); b != Bound::None) {
        result.stop = stop_of(b);
        break;
      }
      DfsFrame& top = stack[height - 1];
      if (top.next == top.children.size()) {
        --height;
        continue;
      }
      const DfsFrame::Child child = top.children[top.next++];
      // Frame `height` would hold a state of depth height - 1.
      if (height - 1 > max_depth) continue;
      DfsFrame& f = push();
      // `top` may have moved: read the child from the frame below by index.
      const DfsFrame& below = stack[height - 2];
      f.code = child.code;
      f.bytes.assign(below.pool.begin() + child.offset,
                     below.pool.begin() + child.offset + child.size);
      decode_state(model, f.bytes, s);
      result.stats.depth = std::max(result.stats.depth, static_cast<std::uint32_t>(height - 2));
      bool terminal = true;
      auto visit = [&](const State& next, std::uint32_t code) -> std::pair<StateId, bool> {
        ++result.stats.transitions;
        encode_state(model, next, bytes);
        if (is_self_loop(bytes, f.bytes)) return {0, false};
        terminal = false;
        return {1, admit(next, code, f)};
      };
      ++result.stats.expanded;
      // Depth first: a set stands only if every successor is new (id 0 is a self-loop).
      const bool kept = layer.expand(
          s, 0, terminal, arcs, visit, [](StateId, std::uint32_t) {}, stopped,
          [](StateId) { return false; });
      if (kept) ++result.stats.reduced_expanded;
      // A stop (another worker's, a bound) may have cut the expansion short, leaving
      // `terminal` set for a state with successors: it is then no terminal state to judge.
      if (failed != nullptr || stopped()) break;
      if (terminal)
        if ((failed = judge.failing_at_terminal(s)) != nullptr) {
          failed_path = path_with(std::nullopt);
          break;
        }
      if (order != nullptr)
        for (std::size_t k = f.children.size(); k > 1; --k)
          std::swap(f.children[k - 1], f.children[order->below(k)]);
      else if (last_first)
        std::reverse(f.children.begin(), f.children.end());
    }
  } catch (...) {
    record_exception(result);
    stop_all();
    if (result.stop != Stop::InternalError) return;
    try {
      result.path = path_with(std::nullopt);
    } catch (...) {
      result.path.clear();  // No path rather than a wrong one.
    }
    return;
  }
  if (failed != nullptr) {
    result.verdict = Verdict::Violated;
    result.property = failed->name;
    result.path = std::move(failed_path);
    result.stop = Stop::None;
    stop_all();
    return;
  }
  result.verdict = Verdict::Incomplete;
  if (result.stop == Stop::None) result.stop = Stop::Approximate;
  if (result.stop != Stop::Approximate && result.stop != Stop::Stopped) stop_all();
}

/// Adds one run's counts to a swarm's: states and transitions summed, the deepest depth.
inline void add_run(Stats& into, const Stats& run) {
  into.states += run.states;
  into.transitions += run.transitions;
  into.expanded += run.expanded;
  into.reduced_expanded += run.reduced_expanded;
  into.depth = std::max(into.depth, run.depth);
  into.reduced = into.reduced || run.reduced;
}

/// The approximate search `options.store` names: one depth-first search, or a swarm.
template <StorableSystem M>
[[nodiscard]] CheckResult explore_approximate(const M& model,
                                              std::span<const Property<M>> properties,
                                              const CheckOptions& options) {
  const auto start = Clock::now();
  Progress progress(options.progress, start, options.progress_label);
  CheckResult result;
  Approximation a{.store = options.store};
  if (options.swarm == 0) {
    const auto search = [&](auto& visited) {
      approximate_dfs(model, properties, options, visited, nullptr, nullptr, start, progress,
                      result);
      a.expected_omitted = visited.expected_omitted();
      result.stats.store_bytes = visited.memory_bytes();
    };
    try {
      if (options.store == StoreKind::HashCompaction) {
        HashCompactionSet visited(mib_to_bytes(options.memory_limit_mb));
        search(visited);
      } else {
        BitstateSet visited(options.bitstate_log2_bits, options.seed);
        search(visited);
        a.fill = visited.fill();
      }
    } catch (...) {  // The store's own allocation: no state was being expanded.
      record_exception(result);
    }
  } else {
    // A swarm: each worker runs bitstate searches with seeds seed, seed + W, seed + 2W, ...
    // until a violation or a bound; the first violation found (lowest seed among those
    // found before the others stopped) is reported.
    const unsigned workers = options.swarm;
    SwarmShared shared;
    struct Worker {
      CheckResult found;  ///< Its violating run, if any, or the run an exception ended.
      std::uint64_t found_seed = 0, runs = 0;
      Stats stats;  ///< Summed over its runs.
      double expected_omitted = 0, fill = 0;
      Stop bound = Stop::None;  ///< The bound that ended its last run, if one did.
    };
    std::vector<Worker> done(workers);
    // A worker's exception (the model's, bad_alloc) ends its run through record_exception()
    // and stops the others; it never leaves the thread (that would be std::terminate).
    const auto work = [&](unsigned w) {
      Worker& me = done[w];
      try {
        Progress progress_of(w == 0 ? options.progress : nullptr, start, options.progress_label);
        for (std::uint64_t seed = options.seed + w;; seed += workers) {
          BitstateSet visited(options.bitstate_log2_bits, seed);
          Random order(seed);
          CheckResult run;
          approximate_dfs(model, properties, options, visited, &order, &shared, start, progress_of,
                          run);
          ++me.runs;
          add_run(me.stats, run.stats);
          me.expected_omitted += visited.expected_omitted();
          me.fill = visited.fill();
          if (run.verdict == Verdict::Violated || ended_on_exception(run)) {
            me.found = std::move(run);
            me.found_seed = seed;
            return;
          }
          if (run.stop != Stop::Approximate) {
            me.bound = run.stop;
            return;
          }
        }
      } catch (...) {  // Outside a search: its bit array's allocation.
        record_exception(me.found);
        shared.stop.store(true, std::memory_order_relaxed);
      }
    };
    std::optional<CoverageBits> coverage;
    std::vector<std::thread> threads;
    try {
      coverage.emplace(options.bitstate_log2_bits);
      shared.coverage = &*coverage;
      for (unsigned w = 0; w < workers; ++w) threads.emplace_back(work, w);
    } catch (...) {  // No array, or no thread (std::system_error): the started ones stop.
      shared.stop.store(true, std::memory_order_relaxed);
      for (auto& t : threads) t.join();
      record_exception(result);
      result.stats.seconds = std::chrono::duration<double>(Clock::now() - start).count();
      return result;
    }
    for (auto& t : threads) t.join();
    result.verdict = Verdict::Incomplete;
    const Worker* winner = nullptr;
    const Worker* error = nullptr;  // The first worker an exception stopped.
    for (const Worker& w : done) {
      if (error == nullptr && ended_on_exception(w.found)) error = &w;
      add_run(result.stats, w.stats);
      a.swarm_runs += w.runs;
      a.expected_omitted += w.expected_omitted;
      a.fill = std::max(a.fill, w.fill);
      if (w.found.verdict == Verdict::Violated &&
          (winner == nullptr || w.found_seed < winner->found_seed))
        winner = &w;
      if (result.stop == Stop::None && w.bound != Stop::None && w.bound != Stop::Stopped)
        result.stop = w.bound;
    }
    if (error != nullptr) {  // A defect or no memory: reported before any verdict.
      result.stop = error->found.stop;
      result.detail = error->found.detail;
      result.path = error->found.path;
    } else if (winner != nullptr) {
      result.verdict = Verdict::Violated;
      result.property = winner->found.property;
      result.path = winner->found.path;
      result.stop = Stop::None;
    }
    if (result.verdict == Verdict::Incomplete && result.stop == Stop::None)
      result.stop = Stop::Approximate;
    a.swarm = workers;
    a.covered_states = coverage->estimated_states();
    result.stats.threads = workers;
    result.stats.store_bytes =
        workers * ((std::size_t{1} << options.bitstate_log2_bits) / 8) + coverage->memory_bytes();
  }
  result.stats.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  result.stats.peak_memory_mb = static_cast<double>(peak_rss_bytes()) / (1024.0 * 1024.0);
  if (options.store == StoreKind::Bitstate) {
    a.log2_bits = options.bitstate_log2_bits;
    a.hash_count = BitstateSet::hash_count;
  }
  result.approximation = a;
  return result;
}

}  // namespace sortcheck::checker::detail
