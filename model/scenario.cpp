#include "model/scenario.hpp"

#include <stdexcept>

namespace sortcheck::model {

std::vector<Cell> boustrophedon(const Rect& r) {
  std::vector<Cell> cells;
  cells.reserve(static_cast<std::size_t>(r.cells()));
  for (int y = r.y0; y <= r.y1; ++y) {
    const bool forward = (y - r.y0) % 2 == 0;
    for (int i = 0; i <= r.x1 - r.x0; ++i) cells.push_back({forward ? r.x0 + i : r.x1 - i, y});
  }
  return cells;
}

int default_inbox_capacity(const Scenario& s) {
  return static_cast<int>(s.objects.size() + 3 * s.subareas.size());
}

World::World(Scenario scenario) : scenario_(std::move(scenario)) {
  const int cells = scenario_.width * scenario_.height;
  if (scenario_.subareas.empty() || scenario_.width < 1 || scenario_.height < 1)
    throw std::invalid_argument("a scenario needs an area and at least one agent");
  if (scenario_.subareas.size() >= 0xFFFF || scenario_.objects.size() >= no_object)
    throw std::invalid_argument("too many agents or objects");
  std::vector<int> owner(static_cast<std::size_t>(cells), -1);
  for (std::size_t a = 0; a < scenario_.subareas.size(); ++a) {
    const Rect& r = scenario_.subareas[a];
    for (const Cell c : boustrophedon(r)) {
      if (c.x < 0 || c.y < 0 || c.x >= scenario_.width || c.y >= scenario_.height ||
          owner[c.y * scenario_.width + c.x] != -1)
        throw std::invalid_argument("subareas must be disjoint and inside the area");
      owner[c.y * scenario_.width + c.x] = static_cast<int>(a);
    }
    sweeps_.push_back(boustrophedon(r));
  }
  object_at_.assign(static_cast<std::size_t>(cells), no_object);
  for (std::size_t o = 0; o < scenario_.objects.size(); ++o) {
    const ObjectSpec& spec = scenario_.objects[o];
    const auto inside = [&](Cell c) {
      return c.x >= 0 && c.y >= 0 && c.x < scenario_.width && c.y < scenario_.height;
    };
    if (!inside(spec.at) || !inside(spec.to))
      throw std::invalid_argument("object outside the area");
    const int cell = spec.at.y * scenario_.width + spec.at.x;
    if (owner[cell] == -1) throw std::invalid_argument("subareas must cover the area");
    if (object_at_[cell] != no_object) throw std::invalid_argument("two objects on one cell");
    if (spec.agents < 1 || spec.agents > agent_count())
      throw std::invalid_argument("an object needs between 1 and N agents");
    object_at_[cell] = static_cast<ObjectId>(o);
    finders_.push_back(static_cast<AgentId>(owner[cell]));
  }
  for (int c = 0; c < cells; ++c)
    if (owner[c] == -1) throw std::invalid_argument("subareas must cover the area");
  capacity_ =
      scenario_.inbox_capacity > 0 ? scenario_.inbox_capacity : default_inbox_capacity(scenario_);
}

}  // namespace sortcheck::model
