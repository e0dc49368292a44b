#pragma once
/// The global state: every agent's local state, the objects, and the messages in flight.
/// A canonical value: ordered containers only, defaulted equality, no clock.

#include <cstdint>
#include <vector>

#include "model/geometry.hpp"
#include "model/message.hpp"
#include "model/phase.hpp"

namespace sortcheck::model {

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
  // Deadlock detection (Lin & Hsu §4.1), `detection` set only; all zero otherwise.
  std::uint16_t waited = 0;   ///< Time units in (I-)WAITING (since the last probe, for probe).
  std::uint16_t heard = 0;    ///< blocked messages heard in this detection round.
  ObjectId best = no_object;  ///< Highest-priority object named in this round.
  std::uint8_t detect = 0;    ///< DetectFlag bits.
  friend constexpr bool operator==(const AgentState&, const AgentState&) = default;
};

/// Bits of AgentState::detect.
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

struct WorldState {
  std::vector<AgentState> agents;
  std::vector<ObjectState> objects;
  std::vector<HeldHelp> held;          ///< Sorted, unique.
  std::vector<Envelope> in_flight;     ///< Sorted by (to, from); per pair in send order.
  std::vector<std::uint64_t> sub_fin;  ///< Bit set per agent: whose sub-fin it has seen.
  bool overflow = false;               ///< A channel exceeded its capacity (a violation).
  bool protocol_error = false;         ///< A message arrived that Figure 1 has no answer for.
  friend bool operator==(const WorldState&, const WorldState&) = default;
};

}  // namespace sortcheck::model
