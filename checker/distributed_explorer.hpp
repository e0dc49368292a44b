#pragma once
/// The distributed exact search (sortcheck-mpi, docs/distributed.md): a level-synchronous
/// BFS over the ranks of a `Transport`, as `explore_parallel` is over threads.
///
/// Every state is owned by one rank, `owner(bytes)`: a hash of its encoding modulo the
/// ranks. A rank keeps its own states in a `StateStore` with dense local ids, each with the
/// (rank, local id, action code) of its parent. Each BFS level is expanded in rounds: a
/// rank expands part of its frontier, the successors go to their owners in one exchange
/// (encoding, parent reference, action code), and the owners insert them, evaluate the
/// `Always` properties on new states and note valid ends. A round ends with a reduction
/// (any frontier left, any bound passed); the level ends when no rank has frontier left,
/// with a second reduction (new states, any violation): the termination detection is this
/// per-level reduction, and the search ends at the first level that adds no state.
///
/// The levels hold the sequential BFS's states, so a complete search gives its state,
/// transition and depth counts. Partial-order reduction keeps them too: the cycle proviso
/// ("every successor new or one level deeper") asks each stubborn successor's owner whether
/// the state was stored before this level began; a set it rejects is expanded in full in a
/// second exchange of the same round.
///
/// What is reported does not depend on the number of ranks: the violation of the
/// shallowest level, the one whose state's encoding is smallest (bytewise); the valid end
/// likewise; a state's parent is the one with the smallest (hash of the parent's encoding,
/// action code) among those that reached it in its first level. The path is rebuilt by
/// walking the parents, one broadcast per step, from the rank that holds each.

#include <algorithm>
#include <array>
#include <cassert>
#include <cstring>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "checker/bounds.hpp"
#include "checker/explorer.hpp"
#include "checker/hash.hpp"
#include "checker/search_core.hpp"
#include "checker/state_store.hpp"
#include "checker/transport.hpp"

namespace sortcheck::checker {

namespace distributed {

inline constexpr std::uint32_t no_rank = std::numeric_limits<std::uint32_t>::max();

/// The rank of `ranks` that owns the state encoded as `bytes`. Mixed again, so that the
/// owner is independent of the bits the store's own table indexes by.
[[nodiscard]] inline unsigned owner(std::span<const std::uint8_t> bytes, unsigned ranks) {
  return static_cast<unsigned>(mix64(hash_bytes(bytes) ^ 0x6a09e667f3bcc909ULL) % ranks);
}

/// How a state was first reached: from state `local` of rank `rank` by the action with
/// `code`; or, for an initial state (rank == no_rank), as the `code`-th initial state.
struct RemoteParent {
  std::uint32_t rank = no_rank, local = 0, code = 0;
};

/// Little-endian-agnostic (same machine type) fixed-width fields in a byte buffer.
template <class T>
void put(std::vector<std::uint8_t>& out, T v) {
  const auto at = out.size();
  out.resize(at + sizeof v);
  std::memcpy(out.data() + at, &v, sizeof v);
}
template <class T>
[[nodiscard]] T take(std::span<const std::uint8_t> in, std::size_t& at) {
  T v;
  if (at + sizeof v > in.size()) throw std::runtime_error("sortcheck-mpi: short message");
  std::memcpy(&v, in.data() + at, sizeof v);
  at += sizeof v;
  return v;
}

/// A state to report (a violation or a valid end) on the rank that holds it. The smaller
/// (depth, encoding) wins: a total order the number of ranks does not change.
struct Candidate {
  bool found = false;
  std::uint32_t depth = 0, local = 0, property = 0;
  std::vector<std::uint8_t> bytes;

  [[nodiscard]] bool beats(std::uint32_t d, std::span<const std::uint8_t> b) const {
    if (!found) return false;
    if (depth != d) return depth < d;
    return std::lexicographical_compare(bytes.begin(), bytes.end(), b.begin(), b.end());
  }
  /// Keeps (d, b) if it beats what is kept.
  void offer(std::uint32_t d, std::span<const std::uint8_t> b, std::uint32_t id,
             std::uint32_t p) {
    if (found && !(d < depth || (d == depth && std::lexicographical_compare(
                                                   b.begin(), b.end(), bytes.begin(), bytes.end()))))
      return;
    found = true;
    depth = d;
    local = id;
    property = p;
    bytes.assign(b.begin(), b.end());
  }
  [[nodiscard]] std::vector<std::uint8_t> serialize() const {
    std::vector<std::uint8_t> out;
    put<std::uint8_t>(out, found ? 1 : 0);
    put(out, depth);
    put(out, local);
    put(out, property);
    out.insert(out.end(), bytes.begin(), bytes.end());
    return out;
  }
  [[nodiscard]] static Candidate parse(std::span<const std::uint8_t> in) {
    Candidate c;
    std::size_t at = 0;
    c.found = take<std::uint8_t>(in, at) != 0;
    c.depth = take<std::uint32_t>(in, at);
    c.local = take<std::uint32_t>(in, at);
    c.property = take<std::uint32_t>(in, at);
    c.bytes.assign(in.begin() + static_cast<std::ptrdiff_t>(at), in.end());
    return c;
  }
};

/// The best of every rank's candidate, and the rank holding it (no_rank if none found).
[[nodiscard]] inline std::pair<Candidate, std::uint32_t> best_of(Transport& net,
                                                                 const Candidate& mine) {
  const Outbox all = net.gather_all(mine.serialize());
  Candidate best;
  std::uint32_t at = no_rank;
  for (std::uint32_t r = 0; r < all.size(); ++r) {
    Candidate c = Candidate::parse(all[r]);
    if (c.found && (!best.found || c.beats(best.depth, best.bytes))) {
      best = std::move(c);
      at = r;
    }
  }
  return {std::move(best), at};
}

/// A successor message before the encoding: parent's local id, action code, parent's key,
/// the proviso's question, the encoding's length.
inline constexpr std::size_t header_bytes = 4 + 4 + 8 + 1 + 4;

/// Appends one successor message to `out`; returns its size.
inline std::size_t put_message(std::vector<std::uint8_t>& out, std::uint32_t parent,
                               std::uint32_t code, std::uint64_t key, bool ask,
                               std::span<const std::uint8_t> bytes) {
  const std::size_t at = out.size(), size = header_bytes + bytes.size();
  out.resize(at + size);  // One growth (geometric) per message, not one per field.
  std::uint8_t* p = out.data() + at;
  const auto n = static_cast<std::uint32_t>(bytes.size());
  const std::uint8_t flag = ask ? 1 : 0;
  std::memcpy(p, &parent, 4);
  std::memcpy(p + 4, &code, 4);
  std::memcpy(p + 8, &key, 8);
  std::memcpy(p + 16, &flag, 1);
  std::memcpy(p + 17, &n, 4);
  std::memcpy(p + header_bytes, bytes.data(), n);
  return size;
}

/// Send budget of one round, bytes: a few MiB, few enough to stay in cache and that every
/// rank receives at most 256 MiB a round.
[[nodiscard]] inline std::size_t round_budget(unsigned ranks) {
  return std::clamp<std::size_t>((std::size_t{256} << 20) / ranks, std::size_t{1} << 20,
                                 std::size_t{4} << 20);
}

}  // namespace distributed

/// Explores `model` over the ranks of `net`, checking `properties`; every rank calls it with
/// the same arguments and gets the same result (but for the seconds and memory figures,
/// which are its own). Breadth-first only; no whole-graph property, graph or checkpoint:
/// those throw std::invalid_argument before anything is exchanged.
template <StorableSystem M>
[[nodiscard("inspect the verdict")]] CheckResult explore_distributed(
    const M& model, std::span<const Property<M>> properties, const CheckOptions& options,
    Transport& net) {
  using State = typename M::State;
  using distributed::Candidate, distributed::RemoteParent, distributed::no_rank,
      distributed::put, distributed::take;
  for (const auto& p : properties)
    if (p.expectation == Expectation::Terminates)
      throw std::invalid_argument("the distributed search cannot check " + std::string(p.name) +
                                  ": it needs the whole state graph on one process");
  if (options.order != SearchOrder::Bfs || options.graph != nullptr ||
      !options.checkpoint.empty() || !options.resume.empty() || options.threads > 1)
    throw std::invalid_argument(
        "the distributed search is a one-thread BFS per rank, without graph or checkpoint");

  const auto start = detail::Clock::now();
  const unsigned ranks = net.size(), me = net.rank();
  detail::Progress progress(options.progress, start, options.progress_label);
  Bounds bounds(options, start);
  CheckResult result;

  const Judge<M> judge(model, properties);
  const StateBound state_bound(options.max_states);
  const ReductionLayer<M> layer(model, options, judge.reads());
  const bool reduce = layer.active();

  StateStore store;                  // This rank's states, local ids in insertion order.
  store.set_budget(&bounds.growth_budget());
  std::vector<RemoteParent> parents;  // By local id.
  std::vector<std::uint64_t> keys;    // Parent keys of the level being inserted.
  StateId level_first = 0, next_first = 0;  // Local ids: the frontier, the next level.
  std::uint64_t total = 0;                  // States of every rank, to the last level.
  std::uint64_t level_states = 0;           // Of every rank, in the level being expanded.
  std::uint64_t transitions = 0, expanded = 0, reduced_expanded = 0;
  Candidate failed, end;
  Bound bound = Bound::None;  // This rank's, until a reduction makes it everyone's.
  std::vector<std::uint8_t> bytes, current;
  State s, received;
  // An exception the model raised on this rank (an internal error): it stops expanding but
  // keeps to the collectives until the round's end, where every rank learns of it.
  std::exception_ptr error;
  StateId error_state = no_state;  // Local id of the state being expanded or received.
  StateId working = no_state;
  auto guarded = [&](auto&& work) {
    if (error) return;
    try {
      work();
    } catch (...) {
      error = std::current_exception();
      error_state = working;
    }
  };

  // The failing property's position in the selection, or no_rank: what a message carries.
  auto first_failing = [&](const State& candidate, Expectation kind) -> std::uint32_t {
    const auto* p = judge.first_failing(candidate, kind);
    return p == nullptr ? no_rank : judge.index_of(p);
  };
  // A state reaching its owner at `depth`, from (`rank`, `local`) by `code`, the parent's
  // key `key`. Returns true if it was stored before this level.
  auto receive = [&](std::span<const std::uint8_t> b, std::uint32_t depth, RemoteParent from,
                     std::uint64_t key) {
    // Variables, not a structured binding: the lambda below captures the id (clang before
    // 16 rejects captured bindings).
    const auto inserted = store.insert(b, Parent{});
    const StateId id = inserted.first;
    if (!inserted.second) {
      if (id < next_first) return true;
      // Reached again in its first level: the smaller (key, code, rank, local) is the parent.
      RemoteParent& p = parents[id];
      std::uint64_t& k = keys[id - next_first];
      if (std::tie(key, from.code, from.rank, from.local) < std::tie(k, p.code, p.rank, p.local)) {
        p = from;
        k = key;
      }
      return false;
    }
    parents.push_back(from);
    keys.push_back(key);
    working = id;
    guarded([&] {  // The message is taken whatever the model does: the exchange stays whole.
      decode_state(model, b, received);
      if (model.is_valid_end(received)) end.offer(depth, b, id, 0);
      if (const auto k = first_failing(received, Expectation::Always); k != no_rank)
        failed.offer(depth, b, id, k);
    });
    return false;
  };
  // The path of action codes from an initial state to state `local` of rank `rank`.
  auto path_to = [&](std::uint32_t rank, std::uint32_t local) {
    std::vector<std::uint32_t> path;
    for (;;) {
      std::array<std::uint64_t, 3> step{};
      if (rank == me) step = {parents[local].rank, parents[local].local, parents[local].code};
      net.broadcast(rank, step);
      path.push_back(static_cast<std::uint32_t>(step[2]));
      if (step[0] == no_rank) break;
      rank = static_cast<std::uint32_t>(step[0]);
      local = static_cast<std::uint32_t>(step[1]);
    }
    std::reverse(path.begin(), path.end());
    return path;
  };
  auto finish = [&](Verdict verdict) {
    if (!ended_on_exception(result)) result.stop = stop_of(bound);
    std::optional<std::vector<std::uint32_t>> end_path;
    if (const auto [best, at] = distributed::best_of(net, end); at != no_rank)
      end_path = path_to(at, best.local);
    std::array<std::uint64_t, 5> sums{transitions, expanded, reduced_expanded,
                                      store.memory_bytes() + parents.capacity() * sizeof(RemoteParent),
                                      store.payload_bytes()};
    net.sum(sums);
    result.stats.transitions = sums[0];
    result.stats.expanded = sums[1];
    result.stats.reduced_expanded = sums[2];
    return finish_search(result, verdict, layer, std::move(end_path),
                         {.states = total, .store_bytes = sums[3], .payload_bytes = sums[4]},
                         state_bound, start);
  };
  // Collective: whether any rank failed; if one did, `result` holds the lowest such rank's
  // exception and the path to its state, on every rank.
  auto failed_anywhere = [&] {
    std::array<std::uint64_t, 1> lowest{error ? std::uint64_t{ranks - me} : 0};
    net.max(lowest);
    if (lowest[0] == 0) return false;
    const auto at = static_cast<std::uint32_t>(ranks - lowest[0]);
    CheckResult mine;
    if (error) {
      try {
        std::rethrow_exception(error);
      } catch (...) {
        record_exception(mine);
      }
    }
    // The end as a byte (InternalError or OutOfMemory), then the message.
    const std::string text = static_cast<char>(mine.stop) + mine.detail;
    const Outbox all =
        net.gather_all(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
    const std::string theirs(all[at].begin(), all[at].end());
    record_exception_text(result, static_cast<Stop>(theirs.at(0)), theirs.substr(1));
    std::array<std::uint64_t, 1> state{error_state};
    net.broadcast(at, state);
    if (result.stop == Stop::InternalError && state[0] != no_state)
      result.path = path_to(at, static_cast<std::uint32_t>(state[0]));
    return true;
  };
  // The level just inserted is complete: counts it, and says whether the search stops.
  auto close_level = [&]() -> std::optional<Verdict> {
    std::array<std::uint64_t, 1> added{store.size() - next_first};
    net.sum(added);
    total += added[0];
    level_states = added[0];
    std::array<std::uint64_t, 1> any_failed{failed.found ? 1u : 0u};
    net.max(any_failed);
    level_first = next_first;
    next_first = static_cast<StateId>(store.size());
    keys.clear();
    if (state_bound.passed(total)) {
      bound = Bound::MaxStates;
      return Verdict::Incomplete;
    }
    if (any_failed[0] != 0) {
      const auto [best, at] = distributed::best_of(net, failed);
      result.property = properties[best.property].name;
      result.stats.depth = best.depth;
      result.path = path_to(at, best.local);
      return Verdict::Violated;
    }
    if (added[0] == 0) return Verdict::Holds;
    return std::nullopt;
  };

  // Level 0: every rank lists the initial states and stores those it owns.
  {
    std::vector<State> initial;
    model.init_states(initial);
    for (std::uint32_t i = 0; i < initial.size(); ++i) {
      encode_state(model, initial[i], bytes);
      if (distributed::owner(bytes, ranks) == me)
        receive(bytes, 0, RemoteParent{no_rank, 0, i}, 0);
    }
    if (failed_anywhere()) return finish(Verdict::Incomplete);
    if (const auto verdict = close_level()) return finish(*verdict);
  }

  // One successor message: parent's local id, action code, parent's key, whether it asks
  // the proviso's question, then the encoding.
  const std::size_t budget = distributed::round_budget(ranks);
  Outbox out(ranks), in(ranks), replies(ranks), answers(ranks);
  std::vector<std::vector<std::uint32_t>> asked(ranks);  // Per owner: the pending set asking.
  struct Pending {
    StateId id;
    bool asking;            // False: refused before asking, expanded in full already.
    bool rejected = false;  // An answer said a successor was stored before this level.
  };
  std::vector<Pending> pending;  // Stubborn sets awaiting the proviso's answers.

  // Inserts what `in` holds, the states of level `depth`; with `answer`, fills `replies`
  // with the proviso's answers, in the order the questions came.
  auto deliver = [&](std::uint32_t depth, bool answer) {
    for (auto& r : replies) r.clear();
    for (std::uint32_t src = 0; src < ranks; ++src) {
      const std::span<const std::uint8_t> msg(in[src]);
      std::size_t at = 0;
      while (at < msg.size()) {
        const auto parent = take<std::uint32_t>(msg, at);
        const auto code = take<std::uint32_t>(msg, at);
        const auto parent_key = take<std::uint64_t>(msg, at);
        const bool ask = take<std::uint8_t>(msg, at) != 0;
        const auto n = take<std::uint32_t>(msg, at);
        if (at + n > msg.size()) throw std::runtime_error("sortcheck-mpi: short message");
        const bool old =
            receive(msg.subspan(at, n), depth, RemoteParent{src, parent, code}, parent_key);
        at += n;
        if (ask && answer) replies[src].push_back(old ? 1 : 0);
      }
    }
  };

  for (std::uint32_t depth = 0;; ++depth) {
    result.stats.depth = depth;
    StateId next = level_first;
    const StateId level_end = next_first;
    const std::uint64_t known = total;  // For the progress line.
    for (;;) {  // Rounds.
      for (auto& o : out) o.clear();
      for (auto& a : asked) a.clear();
      pending.clear();
      std::size_t sent = 0;
      std::uint64_t key = 0;
      StateId from = 0;
      bool terminal = true;
      // Sends successor `next_state` of the state being expanded, by action `code`; returns
      // false for a self-loop (nothing sent).
      auto send = [&](const State& next_state, std::uint32_t code, bool ask) {
        ++transitions;
        encode_state(model, next_state, bytes);
        if (is_self_loop(bytes, current)) return false;
        terminal = false;
        const unsigned to = distributed::owner(bytes, ranks);
        sent += distributed::put_message(out[to], from, code, key, ask, bytes);
        if (ask) asked[to].push_back(static_cast<std::uint32_t>(pending.size() - 1));
        return true;
      };
      // Loads state `id` as the one being expanded.
      auto load = [&](StateId id) {
        from = id;
        working = id;
        store.read(id, current);
        decode_state(model, current, s);
        key = hash_bytes(current);
      };
      auto expand_full = [&](StateId id) {
        terminal = true;
        std::uint32_t index = 0;
        for_each_successor(model, s, [&](const auto&, const State& n) { send(n, index++, false); });
        if (terminal)
          if (const auto* p = judge.failing_at_terminal(s))
            failed.offer(depth, current, id, judge.index_of(p));
      };
      while (next < level_end && sent < budget && bound == Bound::None && !error) {
        if (const Bound b = bounds.passed(); b != Bound::None) {
          bound = b;
          break;
        }
        const StateId id = next++;
        guarded([&] {
          load(id);
          ++expanded;
          bool asking = false;
          if (reduce) {
            terminal = true;
            bool self_loop = false;
            // Entered first: a question sent names it, even if the set fails half way.
            pending.push_back({id, false});
            const bool offered =
                layer.for_each_stubborn_successor(s, [&](std::uint32_t code, const State& n) {
                  if (!send(n, code, true)) self_loop = true;
                });
            // The proviso's half the owners answer (every successor new or one level
            // deeper) comes back with the answers; the rest is decided here.
            asking = ReductionLayer<M>::stands(offered, terminal, self_loop, true);
            // Refused before the answers come (they are ignored): expanded in full now.
            pending.back().asking = asking;
          }
          if (!asking) expand_full(id);
        });
      }
      // Rank 0's view: every rank's states to this level and its own since; the level's size.
      progress.maybe_print(detail::Clock::now(), known + (store.size() - next_first), depth,
                           static_cast<std::size_t>(level_states));
      // The successors to their owners; the proviso's answers back.
      net.exchange(out, in);
      deliver(depth + 1, true);
      if (reduce) {
        net.exchange(replies, answers);
        for (std::uint32_t to = 0; to < ranks; ++to) {
          if (answers[to].size() != asked[to].size())
            throw std::runtime_error("sortcheck-mpi: proviso answers lost");
          for (std::size_t k = 0; k < asked[to].size(); ++k)
            if (answers[to][k] != 0) pending[asked[to][k]].rejected = true;
        }
        // The second exchange: the stubborn sets the proviso rejected, in full.
        for (auto& o : out) o.clear();
        for (const Pending& p : pending) {
          if (!p.asking) continue;
          if (!p.rejected) {
            ++reduced_expanded;
            continue;
          }
          guarded([&] {
            load(p.id);
            expand_full(p.id);
          });
        }
        net.exchange(out, in);
        deliver(depth + 1, false);
      }
      if (failed_anywhere()) return finish(Verdict::Incomplete);
      // The round's reduction: frontier left anywhere, a bound passed anywhere. A rank whose
      // share of the level is done still inserts what the others send: its store's refused
      // doubling counts here too, not only at its next expansion.
      if (bound == Bound::None && bounds.growth_budget().refused()) bound = Bound::MemoryLimit;
      std::array<std::uint64_t, 2> flags{next < level_end ? 1u : 0u,
                                         static_cast<std::uint64_t>(bound)};
      net.max(flags);
      if (flags[1] != static_cast<std::uint64_t>(Bound::None)) {
        bound = static_cast<Bound>(flags[1]);
        return finish(Verdict::Incomplete);
      }
      if (flags[0] == 0) break;
    }
    if (const auto verdict = close_level()) return finish(*verdict);
  }
}

}  // namespace sortcheck::checker
