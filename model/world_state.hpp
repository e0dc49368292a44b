#pragma once
/// The global state: every agent's local state, the objects, and the messages in flight.
/// A canonical value: ordered containers only, defaulted equality, no clock.

#include <cassert>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

#include "model/geometry.hpp"
#include "model/message.hpp"
#include "model/phase.hpp"

namespace sortcheck::model {

/// What a strategy set's waiting scheme (model/strategies/waiting_scheme.hpp) keeps in an
/// agent: deadlock detection's (Lin & Hsu §4.1), the only one. The engine never reads it; a
/// set without a scheme leaves it zero.
struct SchemeState {
  /// Time units in (I-)WAITING (since the last probe, for probe). 32 bits: the timeout
  /// 2(N-1)MTT reaches 2 * 10^9 within the loader's bounds, and a wrapped count would turn
  /// a long wait into a cycle.
  std::uint32_t waited = 0;
  std::uint16_t heard = 0;    ///< blocked messages heard in this detection round.
  ObjectId best = no_object;  ///< Highest-priority object named in this round.
  std::uint8_t detect = 0;    ///< DetectFlag bits.
  friend constexpr bool operator==(const SchemeState&, const SchemeState&) = default;
};

/// One agent's local state.
struct AgentState {
  Phase phase = Phase::Searching;
  Cell pos{};
  std::uint32_t sweep = 0;      ///< Index of the sweep cell it examines next (or returns to).
  ObjectId object = no_object;  ///< The object it finds, offers to, helps with or carries.
  std::uint16_t partners = 0;   ///< As a finder: partners accepted so far for its object.
  /// A large object it found and left unmoved to help another (Lin & Hsu §4.1-§4.3): it
  /// goes back to it once free (docs/model.md "Leaving a group").
  ObjectId own = no_object;
  SchemeState scheme{};  ///< Its strategy set's waiting scheme's own state, if the set has one.
  std::uint8_t slack = 0;     ///< `travel-slack`: extra time units taken on the current leg.
  /// `leave=when-accepted`: the object a waiting agent offered to help with, its place kept
  /// until the answer.
  ObjectId offered = no_object;
  /// `nested-leave=forbidden`: it left a group, and the object it left for has not moved.
  bool left = false;
  friend constexpr bool operator==(const AgentState&, const AgentState&) = default;
};

/// Bits of SchemeState::detect.
enum DetectFlag : std::uint8_t {
  kProbing = 1,   ///< An is-blocked probe is out.
  kAnswered = 2,  ///< A not-blocked arrived since the probe went out.
  kDetected = 4,  ///< It declared deadlock and broadcast blocked.
};

enum class ObjectStatus : std::uint8_t { Unfound, Waiting, Carried, Delivered };

struct ObjectState {
  ObjectStatus status = ObjectStatus::Unfound;
  Cell pos{};
  friend constexpr bool operator==(const ObjectState&, const ObjectState&) = default;
};

/// A *help* that `agent` received but has not answered: when-help queues it until the
/// agent is in a state that accepts help (Lin & Hsu §3, strategy 1). Keyed by object,
/// since each object has exactly one finder.
struct HeldHelp {
  AgentId agent = 0;
  ObjectId object = 0;
  friend constexpr auto operator<=>(const HeldHelp&, const HeldHelp&) = default;
};

/// The most objects Monitors::answered_at_find keeps a bit for.
inline constexpr std::size_t max_happens_before_objects = 64;

/// History that the paper's timed claims need (Fact 1, Lemma 1, Theorem 1), kept only when
/// one of them is checked (ModelOptions::monitors); empty otherwise, so it costs nothing.
/// Bounded: every counter saturates at the claim's threshold. docs/model.md "Timed claims".
struct Monitors {
  std::vector<std::uint32_t> waited;  ///< Per agent: time units in (I-)WAITING, capped.
  /// Per agent: 1 if `waited` reached Theorem 1's 2(N-1)MTT in the last action, the moment
  /// the theorem speaks of (and detection acts on).
  std::vector<std::uint8_t> reached;
  std::vector<std::uint16_t> found_batch;  ///< Per object: sync time units with a large find, up
                                           ///< to and including its own; 0 if not found large.
  std::uint16_t batches = 0;               ///< Time units so far in which a large object was found.
  /// Per batch b (the objects found in one time unit, the paper's L_t): |W_b| at the end of
  /// the last time unit, and the units since it last fell or was 0, capped at 2MTT.
  std::vector<std::uint16_t> w_size;
  std::vector<std::uint32_t> w_steady;  ///< Capped at 2MTT, which may pass 2^16.
  /// Fact 1's happens-before form, kept with the monitors under async when there are at
  /// most 64 objects (docs/model.md "Fact 1 under async"): per object, the objects whose
  /// help some agent had answered with will-help when it was found (bit o).
  std::vector<std::uint64_t> answered_at_find;
  std::uint64_t answered = 0;  ///< The objects whose help some agent has answered (bit o).
  [[nodiscard]] bool on() const { return !waited.empty(); }
  [[nodiscard]] bool tracks_happens_before() const { return !answered_at_find.empty(); }
  /// found_batch and batches are kept: with the monitors, or for `feasible-l=found-together`.
  [[nodiscard]] bool tracks_batches() const { return !found_batch.empty(); }
  friend bool operator==(const Monitors&, const Monitors&) = default;
};

struct WorldState {
  std::vector<AgentState> agents;
  std::vector<ObjectState> objects;
  std::vector<HeldHelp> held;          ///< Sorted, unique.
  std::vector<Envelope> in_flight;     ///< Sorted by (to, from); per pair in send order.
  std::vector<std::uint64_t> sub_fin;  ///< Bit set per agent: whose sub-fin it has seen.
  bool overflow = false;               ///< A channel exceeded its capacity (a violation).
  bool protocol_error = false;         ///< A message arrived that Figure 1 has no answer for.
  Monitors monitors;
  friend bool operator==(const WorldState&, const WorldState&) = default;
};

namespace detail {
/// `to = from` for trivially copyable values: a plain copy when the sizes already agree (a
/// scratch state reused for the successors of one state mostly has its sizes).
template <class T>
void copy_values(std::vector<T>& to, const std::vector<T>& from) {
  static_assert(std::is_trivially_copyable_v<T>);
  if (to.size() != from.size())
    to = from;
  else if (!from.empty())
    std::memcpy(to.data(), from.data(), from.size() * sizeof(T));
}
}  // namespace detail

/// `to = from`, faster on a `to` whose storage is reused (a successor's scratch state). It
/// names every field: a field added to WorldState is added here.
inline void copy_state(WorldState& to, const WorldState& from) {
  detail::copy_values(to.agents, from.agents);
  detail::copy_values(to.objects, from.objects);
  detail::copy_values(to.held, from.held);
  detail::copy_values(to.in_flight, from.in_flight);
  detail::copy_values(to.sub_fin, from.sub_fin);
  to.overflow = from.overflow;
  to.protocol_error = from.protocol_error;
  Monitors& m = to.monitors;
  const Monitors& n = from.monitors;
  detail::copy_values(m.waited, n.waited);
  detail::copy_values(m.reached, n.reached);
  detail::copy_values(m.found_batch, n.found_batch);
  m.batches = n.batches;
  detail::copy_values(m.w_size, n.w_size);
  detail::copy_values(m.w_steady, n.w_steady);
  detail::copy_values(m.answered_at_find, n.answered_at_find);
  m.answered = n.answered;
  assert(to == from);
}

}  // namespace sortcheck::model
