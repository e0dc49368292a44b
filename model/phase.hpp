#pragma once
/// The agent states of the reconstructed Figure 1 (Lin & Hsu §3; protocol.md §2).

#include <cstdint>
#include <string_view>

namespace sortcheck::model {

/// One agent's global state. The `I` variants are entered after the agent finished its
/// own subarea ("The prefix I- is used to indicate an agent in a I- state has finished its
/// subtask", Lin & Hsu §3).
enum class Phase : std::uint8_t {
  Searching,
  Moving,
  IMoving,
  Waiting,
  IWaiting,
  Helping,
  IHelping,
  Returning,
  IReturning,
  SReply,
  RReply,
  IReply,
  SubFinish,
  Idle,
  Finish,
};
inline constexpr int phase_count = 15;

/// The paper's spelling, e.g. "I-WAITING".
[[nodiscard]] constexpr std::string_view paper_name(Phase p) {
  constexpr std::string_view names[] = {"SEARCHING",   "MOVING",  "I-MOVING",  "WAITING",
                                        "I-WAITING",   "HELPING", "I-HELPING", "RETURNING",
                                        "I-RETURNING", "S-REPLY", "R-REPLY",   "I-REPLY",
                                        "SUB-FINISH",  "IDLE",    "FINISH"};
  return names[static_cast<int>(p)];
}

/// The module that owns the state in Figure 1.
[[nodiscard]] constexpr std::string_view module_of(Phase p) {
  switch (p) {
    case Phase::Searching: return "search";
    case Phase::SReply:
    case Phase::RReply:
    case Phase::IReply:
    case Phase::SubFinish:
    case Phase::Idle: return "communication";
    case Phase::Finish: return "-";
    default: return "motion";
  }
}

[[nodiscard]] constexpr bool is_waiting(Phase p) {
  return p == Phase::Waiting || p == Phase::IWaiting;
}
[[nodiscard]] constexpr bool is_moving(Phase p) {
  return p == Phase::Moving || p == Phase::IMoving;
}
[[nodiscard]] constexpr bool is_helping(Phase p) {
  return p == Phase::Helping || p == Phase::IHelping;
}
[[nodiscard]] constexpr bool is_reply(Phase p) {
  return p == Phase::SReply || p == Phase::RReply || p == Phase::IReply;
}

/// True once the agent has finished its own subarea (the I- states, SUB-FINISH, IDLE,
/// FINISH). The others answer *sub-fin* with *busy*.
[[nodiscard]] constexpr bool subtask_done(Phase p) {
  switch (p) {
    case Phase::IMoving:
    case Phase::IWaiting:
    case Phase::IHelping:
    case Phase::IReturning:
    case Phase::IReply:
    case Phase::SubFinish:
    case Phase::Idle:
    case Phase::Finish: return true;
    default: return false;
  }
}

/// The variant of a motion state that matches the agent's subtask status.
[[nodiscard]] constexpr Phase with_subtask(Phase base, bool done) {
  switch (base) {
    case Phase::Moving: return done ? Phase::IMoving : Phase::Moving;
    case Phase::Waiting: return done ? Phase::IWaiting : Phase::Waiting;
    case Phase::Helping: return done ? Phase::IHelping : Phase::Helping;
    case Phase::Returning: return done ? Phase::IReturning : Phase::Returning;
    default: return base;
  }
}

}  // namespace sortcheck::model
