#pragma once
/// The readings of Lin & Hsu. Where the paper leaves a rule open and a verdict can depend
/// on the answer, each answer is a named variant: `--variant KEY=VALUE`, a `[variants]`
/// table in a scenario or family file, listed by `sortcheck variants`. Every variant's
/// default is the model's original reading. docs/model.md "Readings".

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sortcheck::model {

/// How `detection` declares a deadlock (Lin & Hsu §4.1).
enum class DetectionMode : std::uint8_t {
  Timeout,  ///< After 2(N-1)MTT time units in (I-)WAITING (Theorem 1).
  Probe,    ///< An is-blocked broadcast every 2MTT drew no not-blocked.
  /// An oracle: exactly when nothing but detection itself can act anywhere (async only).
  Ideal,
};

/// `timer`: how detection's clock runs under async, which has no time units.
enum class Timer : std::uint8_t {
  Counted,  ///< One unit per step of the waiting agent: 2(N-1)MTT of its own steps.
  AnyStep,  ///< The clock may run out at any waiting step (its counting steps collapsed).
};

/// `delivery`: what one async communication step of an agent takes from its channels.
enum class Delivery : std::uint8_t {
  One,    ///< The oldest message of one channel.
  Inbox,  ///< Every message waiting for it, then select-partner once (as a sync unit does).
};

/// `recovery`: which waiting agents leave for the highest-priority object once a deadlock
/// is detected (§3 strategy 5; the detection set's own reading).
enum class Recovery : std::uint8_t { AnyWaiting, FinderOnly };
/// `priority-leave`: which waiting agents may leave for a higher-priority object (§4.2).
enum class PriorityLeave : std::uint8_t { AnyWaiting, FinderOnly };
/// `stale-help`: whether a queued help outlives the object's need (§3 strategy 1).
enum class StaleHelp : std::uint8_t { Keep, Expire, SubFin };
/// `module-order`: within a sync time unit, communication before search and motion (§5).
enum class ModuleOrder : std::uint8_t { CommunicationFirst, SearchFirst };
/// `feasible-l`: which help requests make up feasible's L (§4.3).
enum class FeasibleL : std::uint8_t { Held, FoundTogether };
/// `leave`: when a waiting agent that offers help elsewhere gives up its place (§4.1-§4.3).
enum class Leave : std::uint8_t { Immediate, WhenAccepted };
/// `nested-leave`: whether an agent that left a group to help another may leave again
/// before the object it left for has moved (§4.2-§4.3).
enum class NestedLeave : std::uint8_t { Allowed, Forbidden };
/// `sorted-sequence`: whether feasible sorts L anew at each decision or keeps L_t's (§4.3).
enum class SortedSequence : std::uint8_t { Recompute, Kept };

struct Readings {
  DetectionMode detection = DetectionMode::Timeout;
  Delivery delivery = Delivery::One;
  Timer timer = Timer::Counted;
  Recovery recovery = Recovery::AnyWaiting;
  PriorityLeave priority_leave = PriorityLeave::AnyWaiting;
  StaleHelp stale_help = StaleHelp::Keep;
  Leave leave = Leave::Immediate;
  NestedLeave nested_leave = NestedLeave::Allowed;
  ModuleOrder module_order = ModuleOrder::CommunicationFirst;
  FeasibleL feasible_l = FeasibleL::Held;
  SortedSequence sorted_sequence = SortedSequence::Recompute;
  std::uint8_t travel_slack = 0;  ///< Extra time units a travel leg may take (sync).
  friend constexpr bool operator==(const Readings&, const Readings&) = default;
};

/// Largest `travel-slack`.
inline constexpr int max_travel_slack = 8;

/// Where a variant's rule applies: a strategy set, a semantics, or everywhere.
struct VariantInfo {
  std::string_view key;
  std::vector<std::string_view> values;  ///< The first is the default.
  std::string_view applies;              ///< e.g. "--strategy priority", "--semantics sync".
  std::string_view passage;              ///< The paper's words it reads.
  std::string_view meaning;              ///< What each value does, in one sentence each.
};

/// Every variant, in the order `sortcheck variants` lists them.
[[nodiscard]] std::span<const VariantInfo> variant_catalogue();

/// Sets `key` to `value` in `r`. Returns "" on success, else what is wrong (unknown key,
/// or the values the key accepts).
[[nodiscard]] std::string set_variant(Readings& r, std::string_view key, std::string_view value);

/// The value `r` gives `key` (a catalogue key).
[[nodiscard]] std::string variant_value(const Readings& r, std::string_view key);

/// "key=value" for each reading of `r` coarser than the default model (`delivery=inbox`,
/// `detection=ideal`): its verdicts are about fewer interleavings, or an oracle's.
[[nodiscard]] std::vector<std::string> coarse_readings(const Readings& r);

/// "key=value" for every variant whose value differs from its default, in catalogue order.
[[nodiscard]] std::vector<std::string> non_default_readings(const Readings& r);

}  // namespace sortcheck::model
