#pragma once
/// A scenario: the area, one subarea per agent, the objects (Lin & Hsu §2), and the
/// immutable facts derived from it that every step consults.

#include <cstdint>
#include <string>
#include <vector>

#include "model/geometry.hpp"
#include "model/message.hpp"
#include "model/readings.hpp"

namespace sortcheck::model {

/// An object o_i = (l_i, d_i, n_i) (Lin & Hsu §2).
struct ObjectSpec {
  Cell at;         ///< l_i, its initial location.
  Cell to;         ///< d_i, its destination.
  int agents = 1;  ///< n_i, agents needed to move it; 1 means small.
};

/// What a scenario file says. Validated by the loader (config/scenario_file.hpp).
struct Scenario {
  std::string name;
  int width = 1;
  int height = 1;
  std::vector<Rect> subareas;  ///< subareas[i] belongs to agent r(i+1).
  std::vector<ObjectSpec> objects;
  int inbox_capacity = 0;  ///< Messages in flight to one agent; 0 picks the default.
  Readings readings;       ///< The [variants] table: the file's reading of the paper.
};

/// A scenario together with the facts derived from it. Immutable once built.
class World {
 public:
  /// Requires a valid scenario (disjoint, covering subareas; objects on distinct cells
  /// inside the area; 1 <= n_i <= N). Throws std::invalid_argument otherwise.
  explicit World(Scenario scenario);

  [[nodiscard]] const Scenario& scenario() const { return scenario_; }
  [[nodiscard]] int agent_count() const { return static_cast<int>(scenario_.subareas.size()); }
  [[nodiscard]] int object_count() const { return static_cast<int>(scenario_.objects.size()); }
  [[nodiscard]] const ObjectSpec& object(ObjectId o) const { return scenario_.objects[o]; }
  /// The cells of agent `a`'s boustrophedon sweep, in visiting order.
  [[nodiscard]] const std::vector<Cell>& sweep(AgentId a) const { return sweeps_[a]; }
  /// The agent whose subarea holds the object's initial location: its only possible finder.
  [[nodiscard]] AgentId finder(ObjectId o) const { return finders_[o]; }
  /// The object initially on `c`, or `no_object`.
  [[nodiscard]] ObjectId object_at(Cell c) const { return object_at_[c.y * scenario_.width + c.x]; }
  /// Maximum travel time between two cells: (W-1)+(H-1) (Lin & Hsu §4.1).
  [[nodiscard]] int mtt() const { return scenario_.width - 1 + scenario_.height - 1; }
  /// Theorem 1's 2(N-1)MTT (Lin & Hsu §4.1): at most 2 * 10^9 within the loader's bounds.
  [[nodiscard]] std::uint32_t deadlock_timeout() const {
    return 2u * static_cast<std::uint32_t>(agent_count() - 1) * static_cast<std::uint32_t>(mtt());
  }
  /// Bound on the messages in flight to one agent.
  [[nodiscard]] int inbox_capacity() const { return capacity_; }
  /// 64-bit words per agent in the sub-fin bit sets.
  [[nodiscard]] int sub_fin_words() const { return (agent_count() + 63) / 64; }

 private:
  Scenario scenario_;
  std::vector<std::vector<Cell>> sweeps_;
  std::vector<AgentId> finders_;
  std::vector<ObjectId> object_at_;
  int capacity_ = 0;
};

/// The default inbox capacity: a help per object plus three messages per other agent
/// (busy, sub-fin, will-help) and one reply (docs/model.md "Channels").
[[nodiscard]] int default_inbox_capacity(const Scenario& s);

/// Boustrophedon order over `r`: row y0 left to right, the next row right to left, ...
[[nodiscard]] std::vector<Cell> boustrophedon(const Rect& r);

}  // namespace sortcheck::model
