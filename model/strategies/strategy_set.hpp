#pragma once
/// The five strategies of Lin & Hsu §3, bundled as a strategy set.
///
/// A strategy set is a stateless policy type that sees only the acting agent's local view
/// (what it knows from its own state and its messages), never the global state. Where the
/// paper leaves a tie open, a strategy returns the *set* of allowed choices, and the model
/// explores every one of them.

#include <concepts>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "model/geometry.hpp"
#include "model/message.hpp"
#include "model/phase.hpp"
#include "model/readings.hpp"
#include "model/strategies/waiting_scheme.hpp"

namespace sortcheck::model {

/// An object's priority (Lin & Hsu §4.2): nearer its destination first, then the lower
/// x, then the lower y. Unique, since objects lie on distinct cells. Less is higher.
struct ObjectPriority {
  int distance = 0;  ///< From the object to its destination.
  int x = 0;
  int y = 0;
  friend constexpr auto operator<=>(const ObjectPriority&, const ObjectPriority&) = default;
};

[[nodiscard]] constexpr ObjectPriority object_priority(Cell at, Cell to) {
  return {distance(at, to), at.x, at.y};
}

/// A queued *help* as the helper sees it: who asked, for what, and how far away it is.
struct HelpRequest {
  AgentId requester = 0;
  ObjectId object = 0;
  Cell at{};
  int agents = 0;    ///< n_i of the object.
  int distance = 0;  ///< From the helper's position to the object.
  ObjectPriority priority{};
  int batch = 0;  ///< As LocalView::object_batch, for this request's object.
  /// The object still waits for its group. A fact of the world, not of the agent's
  /// knowledge: only an oracle reading (`feasible-l=found-together`) reads it.
  bool object_waiting = true;
};

/// What an agent knows of itself when a strategy decides for it.
struct LocalView {
  AgentId self = 0;
  Phase phase = Phase::Searching;
  Cell pos{};
  ObjectId object = no_object;       ///< The object it waits at, helps with or carries.
  int agents_total = 0;              ///< N: the scenario fixes the team, so every agent knows it.
  bool finder = false;               ///< It found `object`.
  int object_agents = 0;             ///< n of `object`, 0 if none.
  ObjectPriority object_priority{};  ///< Of `object`, if any.
  /// Sync, `feasible-l=found-together`: the time unit `object` was found in, among the units
  /// with a large find (1, 2, ...); 0 if not known.
  int object_batch = 0;
  Readings readings{};  ///< The reading of the paper's open rules the agent follows.
  /// `sorted-sequence=kept`: every large object found so far, as the requests its finder
  /// sent (an oracle: the paper's agents all keep L's sequence); empty otherwise.
  std::span<const HelpRequest> found_large{};
};

/// A *will-help* as the requester sees it.
struct Offer {
  AgentId helper = 0;
  Cell pos{};
  int distance = 0;      ///< From the helper's position (when it offered) to the object.
  bool waiting = false;  ///< The helper offered from (I-)WAITING.
};

/// The requests select-help allows the agent to answer; each is explored. Empty when the
/// strategy declines to help now: the requests stay queued.
struct HelpChoice {
  std::vector<std::uint16_t> allowed;  ///< Indices into the request list.
  std::string_view rule;               ///< For traces, e.g. "nearest".
};

/// The partner sets select-partner allows; each is explored. A set holds indices into the
/// offer list; offers outside the chosen set are rejected.
struct PartnerChoice {
  std::vector<std::vector<std::uint16_t>> allowed;  ///< Never empty.
  std::string_view rule;
};

/// Lin & Hsu §3 strategy 5 and §4: what the set does about deadlock, as a label. Prevention
/// and avoidance live in the other strategies; detection in the set's waiting scheme (§4.1).
enum class DeadlockHandling : std::uint8_t { None, Prevention, Avoidance, Detection };

/// A bundle of when-help, select-help and select-partner (load-balancing is embedded in
/// select-partner, Lin & Hsu §3 strategy 4), plus its deadlock handling. A set may add a
/// waiting scheme, `static constexpr const WaitingScheme* scheme`: it must exactly when its
/// handling is Detection.
template <class S>
concept StrategySet = requires(const LocalView& me, std::span<const HelpRequest> requests,
                               std::span<const Offer> offers, int slots) {
  { S::name } -> std::convertible_to<std::string_view>;
  { S::summary } -> std::convertible_to<std::string_view>;
  { S::handling } -> std::convertible_to<DeadlockHandling>;
  { S::when_help(me) } -> std::same_as<bool>;
  { S::select_help(me, requests) } -> std::same_as<HelpChoice>;
  { S::select_partners(me, offers, slots) } -> std::same_as<PartnerChoice>;
}
&&(requires { S::scheme; } == (S::handling == DeadlockHandling::Detection));

/// A strategy set erased to function pointers, so the model is compiled once.
struct StrategyTable {
  std::string_view name;
  std::string_view summary;
  DeadlockHandling handling = DeadlockHandling::None;
  bool (*when_help)(const LocalView&) = nullptr;
  HelpChoice (*select_help)(const LocalView&, std::span<const HelpRequest>) = nullptr;
  PartnerChoice (*select_partners)(const LocalView&, std::span<const Offer>, int) = nullptr;
  const WaitingScheme* scheme = nullptr;  ///< Null: waiting agents only wait.

  /// True if `key` is a reading of this set's scheme.
  [[nodiscard]] constexpr bool declares(std::string_view key) const {
    return scheme != nullptr && scheme->declares(key);
  }
};

template <StrategySet S>
[[nodiscard]] constexpr StrategyTable table_of() {
  StrategyTable t{S::name,       S::summary,      S::handling,
                  &S::when_help, &S::select_help, &S::select_partners};
  if constexpr (requires { S::scheme; }) t.scheme = S::scheme;
  return t;
}

/// Helpers shared by the strategy sets.

/// Indices of the elements with the least `key`.
template <class T, class Key>
[[nodiscard]] std::vector<std::uint16_t> argmin_all(std::span<const T> items, Key key) {
  std::vector<std::uint16_t> best;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (!best.empty() && key(items[i]) > key(items[best.front()])) continue;
    if (!best.empty() && key(items[i]) < key(items[best.front()])) best.clear();
    best.push_back(static_cast<std::uint16_t>(i));
  }
  return best;
}

/// Every set of `slots` offers that takes the least `rank` first: all offers ranked
/// strictly before the cut-off, and every combination of the offers at the cut-off.
[[nodiscard]] std::vector<std::vector<std::uint16_t>> preferred_sets(std::span<const Offer> offers,
                                                                     int slots,
                                                                     int (*rank)(const Offer&));

/// preferred_sets by distance: the nearest first.
[[nodiscard]] std::vector<std::vector<std::uint16_t>> nearest_sets(std::span<const Offer> offers,
                                                                   int slots);

}  // namespace sortcheck::model
