#pragma once
/// The whole model <-> checker contract (cf. Stateright's `Model`, LTSmin's PINS).
///
/// The checker knows nothing of robots: anything satisfying `TransitionSystem` can be
/// explored. Every member is const and deterministic: the same state gives the same
/// actions in the same order, so a trace is rebuilt from action indices alone.

#include <concepts>
#include <cstdint>
#include <cstring>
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
concept TransitionSystem =
    std::regular<typename M::State> && std::copyable<typename M::Action> &&
    requires(const M& m, const typename M::State& s, const typename M::Action& a,
             std::vector<typename M::State>& states, std::vector<typename M::Action>& actions) {
      m.init_states(states);
      m.actions(s, actions);
      { m.next_state(s, a) } -> std::same_as<typename M::State>;
      { m.is_valid_end(s) } -> std::convertible_to<bool>;
    };

/// Optional: `successors(s, out)` appends (action, successor) pairs in the order of
/// `actions(s)`. A model whose actions are costly to enumerate separately offers it.
template <class M>
concept HasSuccessors =
    TransitionSystem<M> &&
    requires(const M& m, const typename M::State& s,
             std::vector<std::pair<typename M::Action, typename M::State>>& out) {
      m.successors(s, out);
    };

/// Optional: a compact byte encoding for the state store. `decode(encode(s)) == s`.
template <class M>
concept HasCodec = TransitionSystem<M> &&
                   requires(const M& m, const typename M::State& s, std::vector<std::uint8_t>& out,
                            std::span<const std::uint8_t> bytes) {
                     m.encode(s, out);
                     { m.decode(bytes) } -> std::same_as<typename M::State>;
                   };

/// A model the checker can store: it has a codec, or a trivially copyable state.
template <class M>
concept StorableSystem =
    TransitionSystem<M> && (HasCodec<M> || std::is_trivially_copyable_v<typename M::State>);

template <TransitionSystem M>
using Successors = std::vector<std::pair<typename M::Action, typename M::State>>;

/// Appends all (action, successor) pairs of `s`, through `successors` when the model has it.
template <TransitionSystem M>
void successors_of(const M& model, const typename M::State& s, Successors<M>& out) {
  if constexpr (HasSuccessors<M>) {
    model.successors(s, out);
  } else {
    std::vector<typename M::Action> actions;
    model.actions(s, actions);
    for (auto& a : actions) {
      auto next = model.next_state(s, a);
      out.emplace_back(std::move(a), std::move(next));
    }
  }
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

/// Inverse of `encode_state`.
template <StorableSystem M>
[[nodiscard]] typename M::State decode_state(const M& model, std::span<const std::uint8_t> bytes) {
  if constexpr (HasCodec<M>) {
    return model.decode(bytes);
  } else {
    typename M::State s;
    std::memcpy(&s, bytes.data(), sizeof s);
    return s;
  }
}

}  // namespace sortcheck::checker
