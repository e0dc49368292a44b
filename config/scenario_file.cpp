#include "config/scenario_file.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <vector>

#include "config/toml_shape.hpp"
#include "model/generator.hpp"
#include "model/names.hpp"

namespace sortcheck::config {

namespace {

using model::Cell;
using model::Rect;

class Loader {
 public:
  Loader(std::string origin, bool family) : origin_(std::move(origin)), family_(family) {}

  [[noreturn]] void fail(const toml::node& at, const std::string& message) const {
    throw ScenarioError(origin_, static_cast<long>(at.source().begin.line), message);
  }
  [[noreturn]] void fail(long line, const std::string& message) const {
    throw ScenarioError(origin_, line, message);
  }

  void only_keys(const toml::table& t, std::initializer_list<std::string_view> allowed,
                 std::string_view where) const {
    for (const auto& [key, node] : t) {
      bool ok = false;
      for (const auto a : allowed) ok = ok || key.str() == a;
      if (!ok)
        throw ScenarioError(origin_, static_cast<long>(key.source().begin.line),
                            fmt::format("unknown key '{}' in {} (allowed: {})", key.str(), where,
                                        fmt::join(allowed, ", ")));
    }
  }

  [[nodiscard]] const toml::node& required(const toml::table& t, std::string_view key,
                                           std::string_view where) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) fail(t, fmt::format("{} needs '{}'", where, key));
    return *n;
  }

  [[nodiscard]] long integer(const toml::node& n, std::string_view what, long lo, long hi) const {
    const auto v = n.value_exact<int64_t>();
    if (!v) fail(n, fmt::format("{} must be an integer", what));
    if (*v < lo || *v > hi)
      fail(n, fmt::format("{} must be between {} and {}, not {}", what, lo, hi, *v));
    return static_cast<long>(*v);
  }

  [[nodiscard]] std::vector<long> integers(const toml::node& n, std::string_view what,
                                           std::size_t count) const {
    const toml::array* a = n.as_array();
    if (a == nullptr || a->size() != count)
      fail(n, fmt::format("{} must be an array of {} integers", what, count));
    std::vector<long> out;
    for (const auto& item : *a) out.push_back(integer(item, what, -1'000'000'000, 1'000'000'000));
    return out;
  }

  [[nodiscard]] model::Scenario load(const toml::table& root);
  [[nodiscard]] RandomFamily load_random(const toml::table& root) const;

  void load_variants(const toml::table& root, model::Readings& readings) const;
  void load_limits(const toml::table& root, int& inbox_capacity) const;
  [[nodiscard]] std::vector<int> axis(const toml::node& n, std::string_view what, long lo,
                                      long hi) const;

 private:
  void load_area(const toml::table& root, model::Scenario& s);
  void load_agents(const toml::table& root, model::Scenario& s, std::vector<long>& lines);
  void load_objects(const toml::table& root, model::Scenario& s);
  void check_cover(const toml::table& root, const model::Scenario& s,
                   const std::vector<long>& lines) const;

  std::string origin_;
  bool family_ = false;
};

const toml::table& table_at(const Loader& l, const toml::node& n, std::string_view what) {
  const toml::table* t = n.as_table();
  if (t == nullptr) l.fail(n, fmt::format("{} must be a table", what));
  return *t;
}

const toml::array& tables_at(const Loader& l, const toml::node& n, std::string_view what) {
  const toml::array* a = n.as_array();
  if (a == nullptr || (!a->empty() && !a->is_array_of_tables()))
    l.fail(n, fmt::format("{} must be an array of tables ([[{}]])", what, what));
  return *a;
}

void Loader::load_area(const toml::table& root, model::Scenario& s) {
  const toml::table& area = table_at(*this, required(root, "area", "the scenario"), "area");
  only_keys(area, {"width", "height"}, "[area]");
  s.width =
      static_cast<int>(integer(required(area, "width", "[area]"), "area.width", 1, max_cells));
  s.height =
      static_cast<int>(integer(required(area, "height", "[area]"), "area.height", 1, max_cells));
  if (static_cast<long>(s.width) * s.height > max_cells)
    fail(area, fmt::format("the area has {} cells; at most {} are supported",
                           static_cast<long>(s.width) * s.height, max_cells));
}

void Loader::load_agents(const toml::table& root, model::Scenario& s, std::vector<long>& lines) {
  const toml::array& agents = tables_at(*this, required(root, "agent", "the scenario"), "agent");
  if (agents.empty() || static_cast<long>(agents.size()) > max_agents)
    fail(root, fmt::format("a scenario needs 1 to {} agents", max_agents));
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const toml::table& t = *agents[i].as_table();
    const std::string where = fmt::format("agent r{}", i + 1);
    only_keys(t, {"subarea"}, where);
    const toml::node& node = required(t, "subarea", where);
    const auto v = integers(node, where + " subarea", 4);
    const Rect r{static_cast<int>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2]),
                 static_cast<int>(v[3])};
    if (r.x0 > r.x1 || r.y0 > r.y1)
      fail(node, where + ": subarea [x0, y0, x1, y1] needs x0 <= x1 and y0 <= y1");
    if (r.x0 < 0 || r.y0 < 0 || r.x1 >= s.width || r.y1 >= s.height)
      fail(node, fmt::format("{}: subarea [{}, {}, {}, {}] has cells outside the {}x{} area", where,
                             r.x0, r.y0, r.x1, r.y1, s.width, s.height));
    for (std::size_t j = 0; j < s.subareas.size(); ++j) {
      const Rect& o = s.subareas[j];
      if (r.x0 <= o.x1 && o.x0 <= r.x1 && r.y0 <= o.y1 && o.y0 <= r.y1)
        fail(node, fmt::format("{}: subarea overlaps r{}'s (line {}) at {}", where, j + 1, lines[j],
                               model::cell_name({std::max(r.x0, o.x0), std::max(r.y0, o.y0)})));
    }
    s.subareas.push_back(r);
    lines.push_back(static_cast<long>(node.source().begin.line));
  }
}

void Loader::check_cover(const toml::table& root, const model::Scenario& s,
                         const std::vector<long>&) const {
  long covered = 0;
  for (const Rect& r : s.subareas) covered += r.cells();
  if (covered == static_cast<long>(s.width) * s.height) return;
  std::vector<bool> owned(static_cast<std::size_t>(s.width) * s.height, false);
  for (const Rect& r : s.subareas)
    for (int y = r.y0; y <= r.y1; ++y)
      for (int x = r.x0; x <= r.x1; ++x) owned[static_cast<std::size_t>(y) * s.width + x] = true;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x)
      if (!owned[static_cast<std::size_t>(y) * s.width + x])
        fail(*root.get("area"),
             fmt::format("subareas do not cover the area: cell {} belongs to no agent",
                         model::cell_name({x, y})));
}

void Loader::load_objects(const toml::table& root, model::Scenario& s) {
  const toml::node* node = root.get("object");
  if (node == nullptr) return;
  const toml::array& objects = tables_at(*this, *node, "object");
  if (static_cast<long>(objects.size()) > max_objects)
    fail(*node, fmt::format("at most {} objects are supported", max_objects));
  std::vector<std::optional<std::size_t>> at_cell(static_cast<std::size_t>(s.width) * s.height);
  const long n = static_cast<long>(s.subareas.size());
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const toml::table& t = *objects[i].as_table();
    const std::string where = fmt::format("object o{}", i + 1);
    only_keys(t, {"at", "to", "agents"}, where);
    auto cell = [&](std::string_view key) {
      const toml::node& c = required(t, key, where);
      const auto v = integers(c, fmt::format("{} {}", where, key), 2);
      if (v[0] < 0 || v[1] < 0 || v[0] >= s.width || v[1] >= s.height)
        fail(c, fmt::format("{}: {} = [{}, {}] is outside the {}x{} area", where, key, v[0], v[1],
                            s.width, s.height));
      return Cell{static_cast<int>(v[0]), static_cast<int>(v[1])};
    };
    const Cell at = cell("at");
    const Cell to = cell("to");
    const toml::node& agents_node = required(t, "agents", where);
    const auto agents = agents_node.value_exact<int64_t>();
    if (!agents) fail(agents_node, where + ": agents must be an integer");
    if (*agents < 1)
      fail(agents_node, fmt::format("{}: agents must be at least 1, not {}", where, *agents));
    if (*agents > n)
      fail(agents_node, fmt::format("{}: needs {} agents but the scenario has N = {} (N < n_max)",
                                    where, *agents, n));
    auto& other = at_cell[static_cast<std::size_t>(at.y) * s.width + at.x];
    if (other)
      fail(*t.get("at"),
           fmt::format("{}: cell {} already holds o{}", where, model::cell_name(at), *other + 1));
    other = i;
    s.objects.push_back({at, to, static_cast<int>(*agents)});
  }
}

model::Scenario Loader::load(const toml::table& root) {
  if (family_)  // A family file: its [family] table is read by cli/family.cpp.
    only_keys(root, {"name", "description", "area", "agent", "limits", "variants", "family"},
              "the family");
  else
    only_keys(root, {"name", "description", "area", "agent", "object", "limits", "variants"},
              "the scenario");
  model::Scenario s;
  if (const toml::node* name = root.get("name")) {
    const auto v = name->value_exact<std::string>();
    if (!v) fail(*name, "name must be a string");
    s.name = *v;
  }
  if (const toml::node* d = root.get("description"); d != nullptr && !d->is_string())
    fail(*d, "description must be a string");
  load_area(root, s);
  std::vector<long> lines;
  load_agents(root, s, lines);
  check_cover(root, s, lines);
  load_objects(root, s);
  load_variants(root, s.readings);
  load_limits(root, s.inbox_capacity);
  return s;
}

void Loader::load_variants(const toml::table& root, model::Readings& readings) const {
  const toml::node* variants = root.get("variants");
  if (variants == nullptr) return;
  // The file's reading of the paper (model/readings.hpp): KEY = "VALUE" (or a number).
  for (const auto& [key, node] : table_at(*this, *variants, "variants")) {
    std::string value;
    if (const auto text = node.value_exact<std::string>())
      value = *text;
    else if (const auto number = node.value_exact<int64_t>())
      value = std::to_string(*number);
    else
      fail(node, fmt::format("variants.{} must be a string", key.str()));
    if (const std::string error = model::set_variant(readings, key.str(), value); !error.empty())
      fail(node, error);
  }
}

void Loader::load_limits(const toml::table& root, int& inbox_capacity) const {
  const toml::node* limits = root.get("limits");
  if (limits == nullptr) return;
  const toml::table& t = table_at(*this, *limits, "limits");
  only_keys(t, {"inbox"}, "[limits]");
  if (const toml::node* inbox = t.get("inbox"))
    inbox_capacity = static_cast<int>(integer(*inbox, "limits.inbox", 1, 1'000'000));
}

/// One integer or an array of them, each in [lo, hi].
std::vector<int> Loader::axis(const toml::node& n, std::string_view what, long lo, long hi) const {
  std::vector<int> out;
  if (const toml::array* a = n.as_array()) {
    if (a->empty()) fail(n, fmt::format("{} must not be empty", what));
    for (const auto& item : *a) out.push_back(static_cast<int>(integer(item, what, lo, hi)));
  } else {
    out.push_back(static_cast<int>(integer(n, what, lo, hi)));
  }
  return out;
}

RandomFamily Loader::load_random(const toml::table& root) const {
  only_keys(root, {"name", "description", "generate", "limits", "variants"}, "the random family");
  RandomFamily f;
  if (const toml::node* name = root.get("name")) {
    const auto v = name->value_exact<std::string>();
    if (!v) fail(*name, "name must be a string");
    f.name = *v;
  }
  const toml::table& g =
      table_at(*this, required(root, "generate", "the random family"), "generate");
  only_keys(g, {"width", "height", "agents", "objects", "agents_needed", "to"}, "[generate]");
  model::GenerateSpec spec;
  spec.width =
      static_cast<int>(integer(required(g, "width", "[generate]"), "generate.width", 1, max_cells));
  spec.height = static_cast<int>(
      integer(required(g, "height", "[generate]"), "generate.height", 1, max_cells));
  if (static_cast<long>(spec.width) * spec.height > max_cells)
    fail(g, fmt::format("the area has {} cells; at most {} are supported",
                        static_cast<long>(spec.width) * spec.height, max_cells));
  const auto agents = axis(required(g, "agents", "[generate]"), "generate.agents", 1, max_agents);
  const auto objects =
      axis(required(g, "objects", "[generate]"), "generate.objects", 0, max_objects);
  if (const toml::node* need = g.get("agents_needed")) {
    const auto v = integers(*need, "generate.agents_needed", 2);
    if (v[0] < 1 || v[0] > v[1])
      fail(*need, "generate.agents_needed must be [lo, hi] with 1 <= lo <= hi");
    spec.need_min = static_cast<int>(v[0]);
    spec.need_max = static_cast<int>(std::min<long>(v[1], max_agents));
  }
  if (const toml::node* to = g.get("to")) {
    const auto v = integers(*to, "generate.to", 2);
    if (v[0] < 0 || v[1] < 0 || v[0] >= spec.width || v[1] >= spec.height)
      fail(*to, fmt::format("generate.to ({}, {}) is outside the {} x {} area", v[0], v[1],
                            spec.width, spec.height));
    spec.to = model::Cell{static_cast<std::int32_t>(v[0]), static_cast<std::int32_t>(v[1])};
  }
  load_variants(root, spec.readings);
  load_limits(root, spec.inbox_capacity);
  for (const int n : agents) {
    try {
      (void)model::tile_area(spec.width, spec.height, n);
    } catch (const std::invalid_argument& e) {
      fail(required(g, "agents", "[generate]"), e.what());
    }
    if (spec.need_min > n)
      fail(g,
           fmt::format("generate.agents_needed starts at {}, more than N = {}", spec.need_min, n));
    for (const int m : objects) {
      if (m > static_cast<long>(spec.width) * spec.height - (spec.to ? 1 : 0))
        fail(required(g, "objects", "[generate]"),
             fmt::format("{} objects do not fit on the {} x {} area", m, spec.width, spec.height));
      model::GenerateSpec point = spec;
      point.agents = n;
      point.objects = m;
      point.name = fmt::format("{}-n{}-m{}", f.name.empty() ? "random" : f.name, n, m);
      f.points.push_back(std::move(point));
    }
  }
  return f;
}

[[nodiscard]] toml::table parse_toml(std::string_view text, const std::string& origin) {
  check_toml_shape(text, origin);
  try {
    return toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(origin, static_cast<long>(e.source().begin.line),
                        std::string(e.description()));
  }
}

}  // namespace

FileKind file_kind(std::string_view text) {
  try {
    check_toml_shape(text, "");
    const toml::table root = toml::parse(text);
    if (root.contains("generate")) return FileKind::RandomFamily;
    if (root.contains("family")) return FileKind::Family;
  } catch (const toml::parse_error&) {
    // The loader reports it, with its line.
  } catch (const ScenarioError&) {
    // So does the loader.
  }
  return FileKind::Scenario;
}

RandomFamily parse_random_family(std::string_view text, const std::string& origin) {
  RandomFamily f = Loader(origin, false).load_random(parse_toml(text, origin));
  if (f.name.empty()) f.name = origin;
  return f;
}

model::Scenario parse_scenario(std::string_view text, const std::string& origin, bool family) {
  const toml::table root = parse_toml(text, origin);
  model::Scenario s = Loader(origin, family).load(root);
  if (s.name.empty()) s.name = origin;
  return s;
}

model::Scenario load_scenario(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw ScenarioError(path, 0, "not a readable file");
  if (const auto size = std::filesystem::file_size(path, ec); !ec && size > max_file_bytes)
    throw ScenarioError(
        path, 0, fmt::format("{} bytes: files of at most {} bytes are read", size, max_file_bytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path, 0, "cannot open the scenario file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), path);
}

std::string scenario_toml(const model::Scenario& s, std::string_view description) {
  auto cell = [](model::Cell c) { return toml::array{c.x, c.y}; };
  toml::array agents, objects;
  for (const Rect& r : s.subareas)
    agents.push_back(toml::table{{"subarea", toml::array{r.x0, r.y0, r.x1, r.y1}}});
  for (const model::ObjectSpec& o : s.objects)
    objects.push_back(toml::table{{"at", cell(o.at)}, {"to", cell(o.to)}, {"agents", o.agents}});
  toml::table root{{"name", s.name},
                   {"description", std::string(description)},
                   {"area", toml::table{{"width", s.width}, {"height", s.height}}},
                   {"agent", agents},
                   {"object", objects}};
  if (s.inbox_capacity > 0) root.insert("limits", toml::table{{"inbox", s.inbox_capacity}});
  toml::table variants;
  for (const std::string& kv : model::non_default_readings(s.readings)) {
    const auto eq = kv.find('=');
    variants.insert(kv.substr(0, eq), kv.substr(eq + 1));
  }
  if (!variants.empty()) root.insert("variants", std::move(variants));
  std::ostringstream out;
  out << root << "\n";
  return out.str();
}

}  // namespace sortcheck::config
