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

namespace sortcheck::model {

/// What an agent knows of itself when a strategy decides for it.
struct LocalView {
  AgentId self = 0;
  Phase phase = Phase::Searching;
  Cell pos{};
  ObjectId object = no_object;  ///< Its own object, if it waits at or carries one.
};

/// A queued *help* as the helper sees it: who asked, for what, and how far away it is.
struct HelpRequest {
  AgentId requester = 0;
  ObjectId object = 0;
  Cell at{};
  int agents = 0;    ///< n_i of the object.
  int distance = 0;  ///< From the helper's position to the object.
};

/// A *will-help* as the requester sees it.
struct Offer {
  AgentId helper = 0;
  Cell pos{};
  int distance = 0;  ///< From the helper's position (when it offered) to the object.
};

/// The requests select-help allows the agent to answer; each is explored.
struct HelpChoice {
  std::vector<std::uint16_t> allowed;  ///< Indices into the request list; never empty.
  std::string_view rule;               ///< For traces, e.g. "nearest".
};

/// The partner sets select-partner allows; each is explored. A set holds indices into the
/// offer list; offers outside the chosen set are rejected.
struct PartnerChoice {
  std::vector<std::vector<std::uint16_t>> allowed;  ///< Never empty.
  std::string_view rule;
};

/// A bundle of when-help, select-help and select-partner (load-balancing is embedded in
/// select-partner, Lin & Hsu §3 strategy 4).
template <class S>
concept StrategySet = requires(const LocalView& me, std::span<const HelpRequest> requests,
                               std::span<const Offer> offers, int slots) {
  { S::name } -> std::convertible_to<std::string_view>;
  { S::summary } -> std::convertible_to<std::string_view>;
  { S::when_help(me) } -> std::same_as<bool>;
  { S::select_help(me, requests) } -> std::same_as<HelpChoice>;
  { S::select_partners(me, offers, slots) } -> std::same_as<PartnerChoice>;
};

/// A strategy set erased to function pointers, so the model is compiled once.
struct StrategyTable {
  std::string_view name;
  std::string_view summary;
  bool (*when_help)(const LocalView&) = nullptr;
  HelpChoice (*select_help)(const LocalView&, std::span<const HelpRequest>) = nullptr;
  PartnerChoice (*select_partners)(const LocalView&, std::span<const Offer>, int) = nullptr;
};

template <StrategySet S>
[[nodiscard]] constexpr StrategyTable table_of() {
  return {S::name, S::summary, &S::when_help, &S::select_help, &S::select_partners};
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

/// Every set of `slots` offers that takes the nearest first: all offers strictly nearer
/// than the cut-off distance, and every combination of the offers at the cut-off.
[[nodiscard]] std::vector<std::vector<std::uint16_t>> nearest_sets(std::span<const Offer> offers,
                                                                   int slots);

}  // namespace sortcheck::model
