#include "model/readings.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <charconv>

namespace sortcheck::model {

namespace {

const std::vector<VariantInfo>& catalogue() {
  static const std::vector<VariantInfo> variants{
      {.key = "detection",
       .values = {"timeout", "probe", "ideal"},
       .applies = "--strategy detection (ideal: --semantics async)",
       .passage = "§4.1, Theorem 1: \"When any agent stays in WAITING or I-WAITING state for "
                  "2(N-1)MTT, the system is deadlocked\"; and the improved scheme with is-blocked",
       .meaning = "timeout: declare after 2(N-1)MTT units in (I-)WAITING; probe: an is-blocked "
                  "broadcast every 2MTT, declare when one drew no not-blocked; ideal: an oracle, "
                  "a waiting agent declares exactly when no action but a declaration is enabled "
                  "anywhere (no message in flight, no group moving, no agent able to act), then "
                  "the blocked messages and the recovery run as under timeout"},
      {.key = "delivery",
       .values = {"one", "inbox"},
       .applies = "--semantics async",
       .passage = "§5: \"At each time step, each agent executes its search, motion and "
                  "communication modules\": one communication step handles what has arrived",
       .meaning = "one: a delivery takes the oldest message of one channel (the finest "
                  "interleaving); inbox: a coarser atomicity, an agent's delivery takes every "
                  "message waiting for it, each sender's in FIFO order and the senders in id "
                  "order, the will-helps answered by one select-partner, as a sync time unit "
                  "does; its verdicts are about fewer interleavings"},
      {.key = "timer",
       .values = {"counted", "any-step"},
       .applies = "--strategy detection, --semantics async",
       .passage = "§4.1: \"When any agent stays in WAITING or I-WAITING state for 2(N-1)MTT\" "
                  "(and the improved scheme's period 2MTT): async has no time units to count",
       .meaning = "counted: a waiting agent's clock advances one unit per step it takes; "
                  "any-step: the clock may run out at any waiting step (each step that would "
                  "count is the period's last). Without the timed claims both give the same "
                  "verdicts (docs/reduction.md \"Detection's clock\"); any-step has fewer "
                  "states"},
      {.key = "recovery",
       .values = {"any-waiting", "finder-only"},
       .applies = "--strategy detection",
       .passage = "§3 strategy 5: \"The lower priority agents will help the highest priority "
                  "agent\"",
       .meaning = "any-waiting: once the blocked round is complete every waiting agent of a "
                  "lower-priority object leaves to help the highest one's finder; finder-only: "
                  "only the lower-priority finders leave, helpers keep waiting where they are "
                  "(as priority-leave=finder-only reads §4.2)"},
      {.key = "priority-leave",
       .values = {"any-waiting", "finder-only"},
       .applies = "--strategy priority",
       .passage = "§4.2: \"An agent in (I-)WAITING state also can offer help if it is not the "
                  "agent having found the highest priority object.\"",
       .meaning = "any-waiting: every waiting agent may leave for a higher-priority object; "
                  "finder-only: only a waiting finder may (helpers keep waiting)"},
      {.key = "stale-help",
       .values = {"keep", "expire", "sub-fin"},
       .applies = "every strategy set",
       .passage = "§3 strategy 1: \"otherwise the message is queued for later processing\"",
       .meaning = "keep: a queued help is answered even when its object no longer needs help "
                  "(the answer is rejected); expire: an oracle reading, an agent drops a queued "
                  "help once its object is carried or delivered or its finder has accepted all "
                  "the partners it needs (no message of the protocol tells the agent so); sub-fin: "
                  "an agent "
                  "drops the helps it holds from an agent whose sub-fin arrives (channels are "
                  "FIFO, so those helps are older, and a finder ends its sweep only after its "
                  "objects have left: each is stale)"},
      {.key = "leave",
       .values = {"immediate", "when-accepted"},
       .applies = "--strategy priority, --strategy feasible (a waiting agent that offers help)",
       .passage = "§4.2 \"An agent in (I-)WAITING state also can offer help\"; §4.3 \"the "
                  "agents in G must exit WAITING\": when it exits is not said",
       .meaning = "immediate: it leaves its group as it sends will-help and awaits the answer "
                  "in R-REPLY; when-accepted: it keeps its place, still waiting, until the "
                  "answer: on accept it leaves and goes HELPING, on reject it stays; its group "
                  "does not move while the answer is out"},
      {.key = "nested-leave",
       .values = {"allowed", "forbidden"},
       .applies = "--strategy priority, --strategy feasible (a waiting agent that offers help)",
       .passage = "§4.2 \"An agent in (I-)WAITING state also can offer help\": whether one "
                  "that has already left its object to help may leave again is not said",
       .meaning = "allowed: every waiting agent may leave by its set's rules; forbidden: an "
                  "agent that left a group waits where it went until that object moves (or "
                  "its offer is rejected), and only then may leave again"},
      {.key = "module-order",
       .values = {"communication-first", "search-first"},
       .applies = "--semantics sync",
       .passage = "§5: \"At each time step, each agent executes its search, motion and "
                  "communication modules.\"",
       .meaning = "communication-first: a unit's deliveries come before the agents' steps; "
                  "search-first: carries and steps first, then the unit's deliveries, so an "
                  "agent acts on a message one step later"},
      {.key = "feasible-l",
       .values = {"held", "found-together"},
       .applies = "--strategy feasible, --semantics sync",
       .passage = "§4.3: \"L_t = {o_i | ... o_i was found by r_j at time t}\", the set the "
                  "feasible sequence is sought in",
       .meaning = "held: L is every help the agent holds (plus its own object); "
                  "found-together: only the helps of objects found in the same time unit "
                  "(the earliest such unit among the objects it holds helps for that still "
                  "wait), and only those still waiting: an oracle of the sync clock"},
      {.key = "sorted-sequence",
       .values = {"recompute", "kept"},
       .applies = "--strategy feasible with feasible-l=found-together",
       .passage = "§4.3: \"The sorted sequence is kept by all agents till all objects in L are "
                  "moved\"",
       .meaning = "recompute: each decision sorts and judges the requests still waiting; kept: "
                  "every decision judges the whole L_t, objects already moved included, until "
                  "every object of L_t is moved (an oracle: the agents know L_t's objects)"},
      {.key = "travel-slack",
       .values = {"0", "1..8"},
       .applies = "--semantics sync",
       .passage = "§4.1: \"Let MTT be the maximum travel time between any two locations\"; "
                  "the model makes every leg take exactly its Manhattan distance",
       .meaning = "J: each leg an agent travels alone (HELPING, RETURNING) may take up to J "
                  "extra time units, every choice explored, so sync covers a range of timings"},
  };
  return variants;
}

template <class E>
struct Named {
  std::string_view name;
  E value;
};

template <class E, std::size_t K>
std::string set_enum(E& field, std::string_view key, std::string_view value,
                     const Named<E> (&names)[K]) {
  for (const auto& n : names)
    if (n.name == value) {
      field = n.value;
      return "";
    }
  std::vector<std::string_view> all;
  for (const auto& n : names) all.push_back(n.name);
  return fmt::format("variant {}: unknown value '{}' (expected {})", key, value,
                     fmt::join(all, "|"));
}

constexpr Named<DetectionMode> detection_names[] = {{"timeout", DetectionMode::Timeout},
                                                    {"probe", DetectionMode::Probe},
                                                    {"ideal", DetectionMode::Ideal}};
constexpr Named<Timer> timer_names[] = {{"counted", Timer::Counted}, {"any-step", Timer::AnyStep}};
constexpr Named<Delivery> delivery_names[] = {{"one", Delivery::One}, {"inbox", Delivery::Inbox}};
constexpr Named<Recovery> recovery_names[] = {{"any-waiting", Recovery::AnyWaiting},
                                              {"finder-only", Recovery::FinderOnly}};
constexpr Named<PriorityLeave> priority_leave_names[] = {
    {"any-waiting", PriorityLeave::AnyWaiting}, {"finder-only", PriorityLeave::FinderOnly}};
constexpr Named<StaleHelp> stale_help_names[] = {{"keep", StaleHelp::Keep},
                                                 {"expire", StaleHelp::Expire},
                                                 {"sub-fin", StaleHelp::SubFin}};
constexpr Named<Leave> leave_names[] = {{"immediate", Leave::Immediate},
                                        {"when-accepted", Leave::WhenAccepted}};
constexpr Named<NestedLeave> nested_leave_names[] = {{"allowed", NestedLeave::Allowed},
                                                     {"forbidden", NestedLeave::Forbidden}};
constexpr Named<ModuleOrder> module_order_names[] = {
    {"communication-first", ModuleOrder::CommunicationFirst},
    {"search-first", ModuleOrder::SearchFirst}};
constexpr Named<SortedSequence> sorted_sequence_names[] = {{"recompute", SortedSequence::Recompute},
                                                           {"kept", SortedSequence::Kept}};
constexpr Named<FeasibleL> feasible_l_names[] = {{"held", FeasibleL::Held},
                                                 {"found-together", FeasibleL::FoundTogether}};

template <class E, std::size_t K>
std::string name_of(E value, const Named<E> (&names)[K]) {
  for (const auto& n : names)
    if (n.value == value) return std::string(n.name);
  return "?";
}

/// Calls `f(field, names)` with the enum field of `r` that `key` names and that field's
/// value names, and returns true; false if `key` names no enum variant. The one list of
/// the enum keys, for both setting and reading them.
template <class R, class F>
bool with_enum_field(R& r, std::string_view key, F&& f) {
  if (key == "detection")
    f(r.detection, detection_names);
  else if (key == "delivery")
    f(r.delivery, delivery_names);
  else if (key == "timer")
    f(r.timer, timer_names);
  else if (key == "recovery")
    f(r.recovery, recovery_names);
  else if (key == "priority-leave")
    f(r.priority_leave, priority_leave_names);
  else if (key == "stale-help")
    f(r.stale_help, stale_help_names);
  else if (key == "leave")
    f(r.leave, leave_names);
  else if (key == "nested-leave")
    f(r.nested_leave, nested_leave_names);
  else if (key == "module-order")
    f(r.module_order, module_order_names);
  else if (key == "feasible-l")
    f(r.feasible_l, feasible_l_names);
  else if (key == "sorted-sequence")
    f(r.sorted_sequence, sorted_sequence_names);
  else
    return false;
  return true;
}

}  // namespace

std::span<const VariantInfo> variant_catalogue() { return catalogue(); }

std::string set_variant(Readings& r, std::string_view key, std::string_view value) {
  std::string error;
  if (with_enum_field(r, key, [&](auto& field, const auto& names) {
        error = set_enum(field, key, value, names);
      }))
    return error;
  if (key == "travel-slack") {
    int j = -1;
    const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), j);
    if (ec != std::errc{} || end != value.data() + value.size() || j < 0 || j > max_travel_slack)
      return fmt::format("variant travel-slack: '{}' is not a number of time units 0..{}", value,
                         max_travel_slack);
    r.travel_slack = static_cast<std::uint8_t>(j);
    return "";
  }
  std::vector<std::string_view> keys;
  for (const VariantInfo& v : catalogue()) keys.push_back(v.key);
  return fmt::format("unknown variant '{}' (expected {}; see 'sortcheck variants')", key,
                     fmt::join(keys, "|"));
}

std::string variant_value(const Readings& r, std::string_view key) {
  std::string value;
  if (with_enum_field(r, key,
                      [&](const auto& field, const auto& names) { value = name_of(field, names); }))
    return value;
  if (key == "travel-slack") return std::to_string(r.travel_slack);
  return "";
}

std::vector<std::string> coarse_readings(const Readings& r) {
  std::vector<std::string> out;
  if (r.delivery == Delivery::Inbox) out.emplace_back("delivery=inbox");
  if (r.detection == DetectionMode::Ideal) out.emplace_back("detection=ideal");
  return out;
}

std::vector<std::string> non_default_readings(const Readings& r) {
  const Readings defaults;
  std::vector<std::string> out;
  for (const VariantInfo& v : catalogue())
    if (const std::string value = variant_value(r, v.key); value != variant_value(defaults, v.key))
      out.push_back(fmt::format("{}={}", v.key, value));
  return out;
}

}  // namespace sortcheck::model
