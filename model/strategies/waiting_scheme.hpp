#pragma once
/// A deadlock-handling scheme that acts while agents wait, as Lin & Hsu §4.1's detection
/// does: the part of a strategy set that is not a choice over a local view but rules of its
/// own, with its own agent state (SchemeState), its own messages and its own readings. The
/// engine calls its hooks; they act through SchemeContext (model/scheme_context.hpp), the
/// engine's few operations a scheme may use. A set without a scheme leaves waiting to the
/// engine: a waiting agent then only waits (Lin & Hsu §3).

#include <span>
#include <string_view>

#include "model/message.hpp"

namespace sortcheck::model {

class SchemeContext;
struct SchemeState;

struct WaitingScheme {
  /// The `sortcheck variants` keys only this scheme reads. The first names its mode in
  /// summaries and traces ("detection: timeout").
  std::span<const std::string_view> readings;
  /// Whether a waiting agent with this state still has a step of the scheme's.
  bool (*may_wait)(const SchemeState& me) = nullptr;
  /// One time unit of a waiting agent: count, probe or declare. False if it did nothing.
  bool (*on_waiting)(SchemeContext& engine, AgentId a) = nullptr;
  /// One of the scheme's own messages (blocked, is-blocked, not-blocked) delivered.
  void (*on_message)(SchemeContext& engine, const Envelope& e) = nullptr;
  /// The agent left (I-)WAITING: its round is over.
  void (*on_stop_waiting)(SchemeState& me) = nullptr;
  /// Its messages repeat with every round, so no bound on what is in flight to an agent
  /// holds and the partial-order reduction keeps deliveries out of its sets
  /// (docs/reduction.md "Actions and what they touch").
  bool unbounded_messages = false;

  /// True if `key` is one of the scheme's readings.
  [[nodiscard]] constexpr bool declares(std::string_view key) const {
    for (const std::string_view k : readings)
      if (k == key) return true;
    return false;
  }
};

}  // namespace sortcheck::model
