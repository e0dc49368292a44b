#pragma once
/// The model's actions. The same engine operations compose into both semantics: `sync`
/// has one action per time unit (`Tick`), `async` one per agent step, message delivery or
/// group move. `choices` records how each nondeterministic choice inside was resolved.

#include <cstdint>
#include <string_view>
#include <vector>

namespace sortcheck::model {

enum class ActionKind : std::uint8_t {
  Tick,     ///< sync: every agent's modules run for one time unit.
  Deliver,  ///< async: the oldest message from `peer` to `agent` is delivered and handled.
  Step,     ///< async: agent `agent` takes one step of its own activity.
  Carry,    ///< async: the group carrying object `agent` moves it one cell.
  /// async, `delivery=inbox`: every message waiting for `agent` is delivered and handled.
  Receive,
};

[[nodiscard]] constexpr std::string_view kind_name(ActionKind k) {
  constexpr std::string_view names[] = {"tick", "deliver", "step", "carry", "receive"};
  return names[static_cast<int>(k)];
}

struct Action {
  ActionKind kind = ActionKind::Tick;
  std::uint16_t agent = 0;  ///< Receiver, stepping agent, or carried object.
  std::uint16_t peer = 0;   ///< Sender, for Deliver (0 otherwise).
  std::vector<std::uint16_t> choices;
  friend bool operator==(const Action&, const Action&) = default;
};

}  // namespace sortcheck::model
