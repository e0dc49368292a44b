#pragma once
/// Tiny transition systems with known state spaces, for testing the explorers alone.

#include <cstdint>
#include <vector>

namespace sortcheck::testing {

/// A walker on a W x H grid from (0,0), stepping right or up. W*H states,
/// (W-1)H + W(H-1) transitions; (W-1, H-1) is its only terminal state and a valid end.
struct GridWalk {
  struct State {
    std::int32_t x = 0, y = 0;
    friend bool operator==(const State&, const State&) = default;
  };
  enum class Action { Right, Up };
  int width = 3, height = 3;

  void init_states(std::vector<State>& out) const { out.push_back({}); }
  void actions(const State& s, std::vector<Action>& out) const {
    if (s.x + 1 < width) out.push_back(Action::Right);
    if (s.y + 1 < height) out.push_back(Action::Up);
  }
  [[nodiscard]] State next_state(const State& s, Action a) const {
    return a == Action::Right ? State{s.x + 1, s.y} : State{s.x, s.y + 1};
  }
  [[nodiscard]] bool is_valid_end(const State& s) const {
    return s.x + 1 == width && s.y + 1 == height;
  }
};

/// A counter modulo `n` that can add 1 or 2, plus a sink: from `stop` it can only stay.
/// n states, 2n - 2 transitions, plus one self-loop at `stop`, which is terminal and
/// not a valid end (a "stuck" state) unless `stop_is_fine`.
struct Counter {
  struct State {
    std::uint32_t value = 0;
    friend bool operator==(const State&, const State&) = default;
  };
  using Action = std::uint32_t;  // The amount added; 0 is "stay".
  std::uint32_t n = 10;
  std::uint32_t stop = 7;
  bool stop_is_fine = false;

  void init_states(std::vector<State>& out) const { out.push_back({}); }
  void actions(const State& s, std::vector<Action>& out) const {
    if (s.value == stop) {
      out.push_back(0);
      return;
    }
    out.push_back(1);
    out.push_back(2);
  }
  [[nodiscard]] State next_state(const State& s, Action a) const { return {(s.value + a) % n}; }
  [[nodiscard]] bool is_valid_end(const State& s) const { return stop_is_fine && s.value == stop; }
};

}  // namespace sortcheck::testing
