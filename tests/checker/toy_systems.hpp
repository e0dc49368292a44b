#pragma once
/// Tiny transition systems with known state spaces, for testing the explorers alone.

#include <array>
#include <cstdint>
#include <stdexcept>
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

/// A GridWalk whose model fails, as a defect would: expanding (`fail_x`, `fail_y`) throws.
/// The searches must end on it as an internal error, never as a verdict.
struct FailingWalk : GridWalk {
  std::int32_t fail_x = 1, fail_y = 1;
  [[nodiscard]] State next_state(const State& s, Action a) const {
    if (s.x == fail_x && s.y == fail_y) throw std::logic_error("injected failure");
    return GridWalk::next_state(s, a);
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

/// `k` independent counters (k <= 4) over 0..n-1: action i adds 1 to counter i, if below
/// n - 1, or wraps it to 0 when `wrap`. n^k states; all at n - 1 is the valid end, terminal
/// unless `wrap`. With a reduction: the stubborn set is the lowest counter that can move
/// (the counters are independent, and the toy's properties read nothing).
struct Counters {
  struct State {
    std::array<std::uint8_t, 4> v{};
    friend bool operator==(const State&, const State&) = default;
  };
  using Action = std::uint32_t;
  std::uint32_t k = 3;
  std::uint32_t n = 10;
  bool wrap = false;

  [[nodiscard]] bool can(const State& s, Action i) const { return wrap || s.v[i] + 1u < n; }
  void init_states(std::vector<State>& out) const { out.push_back({}); }
  void actions(const State& s, std::vector<Action>& out) const {
    for (Action i = 0; i < k; ++i)
      if (can(s, i)) out.push_back(i);
  }
  [[nodiscard]] State next_state(const State& s, Action i) const {
    State t = s;
    t.v[i] = static_cast<std::uint8_t>((s.v[i] + 1u) % n);
    return t;
  }
  [[nodiscard]] bool is_valid_end(const State& s) const {
    for (std::uint32_t i = 0; i < k; ++i)
      if (s.v[i] + 1u != n) return false;
    return true;
  }
  [[nodiscard]] bool reduction_applies(std::uint32_t reads) const { return reads == 0; }
  template <class Visit>
  bool for_each_reduced_successor(const State& s, std::uint32_t reads, Visit&& visit) const {
    std::vector<Action> set;
    reduced_actions(s, reads, set);
    for (const Action i : set) visit(i, next_state(s, i));
    return !set.empty();
  }
  /// The lowest movable counter, if another can move too (a stubborn set must be smaller).
  void reduced_actions(const State& s, std::uint32_t, std::vector<Action>& out) const {
    std::vector<Action> all;
    actions(s, all);
    if (all.size() >= 2) out.push_back(all.front());
  }
};

/// Counters whose reduction fails half way at `fail`: one successor is visited, then the
/// model throws (a stubborn set whose questions are already out, in the distributed search).
struct FailingCounters : Counters {
  State fail{{3, 1, 0, 0}};  // Reached by the reduced search of k = 3, n = 4.
  template <class Visit>
  bool for_each_reduced_successor(const State& s, std::uint32_t reads, Visit&& visit) const {
    if (s == fail) {
      visit(Action{0}, next_state(s, 0));
      throw std::logic_error("injected failure");
    }
    return Counters::for_each_reduced_successor(s, reads, visit);
  }
};

/// A needle deep in a haystack: `a` climbs to `top` one step at a time while `b`, 20 bits,
/// takes any of 16 new values a step. The advance is the last action listed, so a
/// depth-first search that takes the last successor first (the exact DFS's stack, the
/// race's worker) climbs straight to a = top, while a breadth-first search must store about
/// 2^20 states per value of `a` before it gets there (the race's test case).
struct DeepNeedle {
  struct State {
    std::uint32_t a = 0, b = 0;
    friend bool operator==(const State&, const State&) = default;
  };
  using Action = std::uint32_t;  // 0..15: b's new low digit; 16: advance.
  std::uint32_t top = 40;

  void init_states(std::vector<State>& out) const { out.push_back({}); }
  void actions(const State& s, std::vector<Action>& out) const {
    for (Action v = 0; v < 16; ++v) out.push_back(v);
    if (s.a < top) out.push_back(16);
  }
  [[nodiscard]] State next_state(const State& s, Action v) const {
    if (v == 16) return {s.a + 1, s.b};
    return {s.a, ((s.b << 4) | v) & 0xFFFFFu};
  }
  [[nodiscard]] bool is_valid_end(const State&) const { return false; }
};

}  // namespace sortcheck::testing
