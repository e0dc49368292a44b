#pragma once
/// The whole model <-> checker contract (cf. Stateright's `Model`, LTSmin's PINS).
///
/// The checker knows nothing of robots: anything satisfying `TransitionSystem` can be
/// explored. Every member is const and deterministic: the same state gives the same
/// actions in the same order, so a trace is rebuilt from action indices alone.

#include <concepts>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace sortcheck::checker {

/// Required: `init_states(out)` appends the initial states; `actions(s, out)` appends one
/// action per nondeterministic choice; `next_state(s, a)` returns the successor;
/// `is_valid_end(s)` tells a terminal state that is fine (the task is finished).
template <class M>
concept TransitionSystem = std::regular<typename M::State> && std::copyable<typename M::Action> &&
    requires(const M& m, const typename M::State& s, const typename M::Action& a,
             std::vector<typename M::State>& states, std::vector<typename M::Action>& actions) {
  m.init_states(states);
  m.actions(s, actions);
  { m.next_state(s, a) } -> std::same_as<typename M::State>;
  { m.is_valid_end(s) } -> std::convertible_to<bool>;
};

/// Optional: `for_each_successor(s, visit)` calls `visit(action, successor)` for every
/// action of `s`, in the order of `actions(s)`. A model that can build successors without
/// allocating (reusing one scratch state) offers it; the explorer prefers it.
template <class M>
concept HasSuccessorVisitor = TransitionSystem<M> &&
    requires(const M& m, const typename M::State& s,
             void (*visit)(const typename M::Action&, const typename M::State&)) {
  m.for_each_successor(s, visit);
};

/// Optional: partial-order reduction. `reduction_applies(reads)` says whether the model can
/// reduce soundly for properties reading `reads` (the OR of their `Property::reads`);
/// `for_each_reduced_successor(s, reads, visit)` visits the successors of a stubborn set of
/// `s` smaller than all its actions and returns true, or visits nothing and returns false;
/// `reduced_actions(s, reads, out)` lists the actions it visits, in its order. The explorer
/// adds the cycle proviso (C3) and rebuilds traces over the full action list.
template <class M>
concept HasReduction = TransitionSystem<M> && std::equality_comparable<typename M::Action> &&
    requires(const M& m, const typename M::State& s, std::uint32_t reads,
             std::vector<typename M::Action>& out,
             void (*visit)(const typename M::Action&, const typename M::State&)) {
  { m.reduction_applies(reads) } -> std::convertible_to<bool>;
  { m.for_each_reduced_successor(s, reads, visit) } -> std::convertible_to<bool>;
  m.reduced_actions(s, reads, out);
};

/// Optional: a compact byte encoding for the state store. `decode(encode(s)) == s`.
template <class M>
concept HasCodec = TransitionSystem<M> &&
    requires(const M& m, const typename M::State& s, std::vector<std::uint8_t>& out,
             std::span<const std::uint8_t> bytes) {
  m.encode(s, out);
  { m.decode(bytes) } -> std::same_as<typename M::State>;
};

/// Optional: the codec's bytes come in `part_count()` parts, and `encode_parts(s, out, ends)`
/// writes `encode`'s bytes with the offset where part k ends in `ends[k]`. The sequential
/// explorer then keeps states as trees of shared parts (checker/tree_store.hpp): parts
/// that many states share, such as one agent's local state, are stored once.
template <class M>
concept HasParts = HasCodec<M> &&
    requires(const M& m, const typename M::State& s, std::vector<std::uint8_t>& out,
             std::span<std::uint32_t> ends) {
  { m.part_count() } -> std::convertible_to<std::size_t>;
  m.encode_parts(s, out, ends);
};

/// A model the checker can store: it has a codec, or a trivially copyable state.
template <class M>
concept StorableSystem = TransitionSystem<M> &&
    (HasCodec<M> || std::is_trivially_copyable_v<typename M::State>);

/// Calls `visit(action, successor)` for every action of `s`, in order.
template <TransitionSystem M, class Visit>
void for_each_successor(const M& model, const typename M::State& s, Visit&& visit) {
  if constexpr (HasSuccessorVisitor<M>) {
    model.for_each_successor(s, visit);
  } else {
    std::vector<typename M::Action> actions;
    model.actions(s, actions);
    for (const auto& a : actions) visit(a, model.next_state(s, a));
  }
}

/// True if `s` can never be left: it has no successor, or every one is `s` itself. At most
/// `limit` successors are looked at; past them the answer is false (it cannot tell).
template <TransitionSystem M>
[[nodiscard]] bool only_self_loops(const M& model, const typename M::State& s,
                                   std::size_t limit = std::numeric_limits<std::size_t>::max()) {
  std::size_t seen = 0;
  bool leaves = false;
  for_each_successor(model, s, [&](const typename M::Action&, const typename M::State& next) {
    if (!leaves && (++seen > limit || !(next == s))) leaves = true;
  });
  return !leaves;
}

/// Encodes `s` into `out` (cleared first) with the model's codec or as raw bytes.
template <StorableSystem M>
void encode_state(const M& model, const typename M::State& s, std::vector<std::uint8_t>& out) {
  out.clear();
  if constexpr (HasCodec<M>) {
    model.encode(s, out);
  } else {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&s);
    out.assign(p, p + sizeof s);
  }
}

/// Inverse of `encode_state`, into `s` (reusing its storage where the model can).
template <StorableSystem M>
void decode_state(const M& model, std::span<const std::uint8_t> bytes, typename M::State& s) {
  if constexpr (requires { model.decode_into(bytes, s); }) {
    model.decode_into(bytes, s);
  } else if constexpr (HasCodec<M>) {
    s = model.decode(bytes);
  } else {
    std::memcpy(&s, bytes.data(), sizeof s);
  }
}

/// `decode_state` of bytes this search's store holds, which the model encoded itself: a
/// model's `decode_stored` may skip the checks that bytes from elsewhere (a checkpoint)
/// need.
template <StorableSystem M>
void decode_stored_state(const M& model, std::span<const std::uint8_t> bytes,
                         typename M::State& s) {
  if constexpr (requires { model.decode_stored(bytes, s); })
    model.decode_stored(bytes, s);
  else
    decode_state(model, bytes, s);
}

}  // namespace sortcheck::checker
