#pragma once
/// The protocol's messages (Lin & Hsu §3) and the envelopes that carry them.

#include <array>
#include <cstdint>
#include <string_view>

#include "model/geometry.hpp"

namespace sortcheck::model {

using AgentId = std::uint16_t;
using ObjectId = std::uint16_t;
inline constexpr ObjectId no_object = 0xFFFF;
inline constexpr AgentId no_agent = 0xFFFF;  ///< The loader admits fewer agents.

enum class MessageKind : std::uint8_t {
  Help,      ///< Broadcast by a finder of a large object: "I need help with `object`".
  WillHelp,  ///< To the requester: "I can help with `object`; I am at `pos`".
  Accept,    ///< From the requester: "you are my partner for `object`".
  Reject,    ///< From the requester: "I do not need you for `object`".
  SubFin,    ///< Broadcast: "my subtask is finished".
  Busy,      ///< Reply to sub-fin: "my subtask is not finished".
  // Deadlock detection (Lin & Hsu §3 strategy 5, §4.1); only the `detection` set sends them.
  Blocked,     ///< Broadcast on detecting a deadlock: "I wait at `object`".
  IsBlocked,   ///< Probe broadcast every 2 MTT while waiting: "is anyone not waiting?".
  NotBlocked,  ///< Reply to is-blocked from an agent not in (I-)WAITING.
};
inline constexpr int message_kind_count = 9;

/// Messages sent, by kind (MessageKind order).
using MessageTally = std::array<std::uint64_t, message_kind_count>;

[[nodiscard]] constexpr std::string_view paper_name(MessageKind k) {
  constexpr std::string_view names[] = {"help", "will-help", "accept",     "reject",     "sub-fin",
                                        "busy", "blocked",   "is-blocked", "not-blocked"};
  return names[static_cast<int>(k)];
}

/// A message in flight from `from` to `to`. `age` counts the time units it has already
/// spent in flight (sync semantics with latency > 1 only; otherwise 0).
struct Envelope {
  AgentId to = 0;
  AgentId from = 0;
  MessageKind kind = MessageKind::Help;
  std::uint8_t age = 0;
  ObjectId object = no_object;
  Cell pos{};            ///< will-help: the sender's position when it offered.
  bool waiting = false;  ///< will-help: the sender was in (I-)WAITING (Lin & Hsu §4.2).
  friend constexpr bool operator==(const Envelope&, const Envelope&) = default;
};

}  // namespace sortcheck::model
