#include "cli/trace.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>

#include "model/format.hpp"
#include "model/state_codec.hpp"

namespace sortcheck::cli {

namespace {

using model::AgentId;
using model::ObjectId;

[[nodiscard]] std::string hex(const std::vector<std::uint8_t>& bytes) {
  std::string out;
  for (const std::uint8_t b : bytes) out += fmt::format("{:02x}", b);
  return out;
}

void full_state(std::string& out, const Model& m, const model::WorldState& s) {
  for (std::size_t a = 0; a < s.agents.size(); ++a)
    out += fmt::format("  {}\n", model::agent_text(m, s, static_cast<AgentId>(a)));
  for (std::size_t o = 0; o < s.objects.size(); ++o)
    out += fmt::format("  {}\n", model::object_text(m, s, static_cast<ObjectId>(o)));
  if (s.in_flight.empty()) {
    out += "  in flight: none\n";
  } else {
    std::vector<std::string> msgs;
    for (const auto& e : s.in_flight)
      msgs.push_back(fmt::format("{} {}->{}", model::message_text(e), model::agent_name(e.from),
                                 model::agent_name(e.to)));
    out += fmt::format("  in flight: {}\n", fmt::join(msgs, "; "));
  }
}

/// "help(o1) to r2, r3, r4; busy to r1".
[[nodiscard]] std::string sent_text(const std::vector<model::Envelope>& sent) {
  std::vector<std::pair<std::string, std::vector<std::string>>> groups;
  for (const auto& e : sent) {
    const std::string what = model::message_text(e);
    auto it =
        std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.first == what; });
    if (it == groups.end()) {
      groups.push_back({what, {}});
      it = groups.end() - 1;
    }
    it->second.push_back(model::agent_name(e.to));
  }
  std::vector<std::string> parts;
  for (const auto& [what, to] : groups)
    parts.push_back(fmt::format("{} to {}", what, fmt::join(to, ", ")));
  return fmt::format("{}", fmt::join(parts, "; "));
}

}  // namespace

std::string step_text(const model::WorldState& before, const model::WorldState& after,
                      const model::StepLog& log) {
  std::string out;
  for (std::size_t a = 0; a < after.agents.size(); ++a) {
    const auto& was = before.agents[a];
    const auto& now = after.agents[a];
    const auto& l = log.agents[a];
    if (was == now && l.received.empty() && l.sent.empty() && l.notes.empty()) continue;
    std::string change(model::paper_name(was.phase));
    for (const model::Phase p : l.phases) change += fmt::format(" -> {}", model::paper_name(p));
    const std::string where =
        was.pos == now.pos
            ? fmt::format("at {}", model::cell_name(now.pos))
            : fmt::format("{} -> {}", model::cell_name(was.pos), model::cell_name(now.pos));
    const std::string module =
        !l.module.empty() ? l.module : std::string(model::module_of(was.phase));
    const std::string waited = now.scheme.waited != was.scheme.waited && now.scheme.waited != 0
                                   ? fmt::format(", waited {}", now.scheme.waited)
                                   : "";
    out += fmt::format("  {} [{}] {} {}{}\n", model::agent_name(static_cast<AgentId>(a)), module,
                       change, where, waited);
    if (!l.received.empty()) {
      std::vector<std::string> got;
      for (const auto& e : l.received)
        got.push_back(fmt::format("{} from {}", model::message_text(e), model::agent_name(e.from)));
      out += fmt::format("      received: {}\n", fmt::join(got, "; "));
    }
    for (const auto& n : l.notes) out += fmt::format("      {}\n", n);
    if (!l.sent.empty()) out += fmt::format("      sent: {}\n", sent_text(l.sent));
  }
  for (const auto& e : log.events) out += fmt::format("  {}\n", e);
  return out;
}

std::vector<std::string> decision_notes(const model::StepLog& log) {
  std::vector<std::string> notes;
  for (std::size_t g = 0; g < log.agents.size(); ++g)
    for (const std::string& n : log.agents[g].notes)
      notes.push_back(fmt::format("{} {}", model::agent_name(static_cast<AgentId>(g)), n));
  return notes;
}

std::string action_path_text(std::span<const std::uint32_t> indices) {
  return fmt::format("{}", fmt::join(indices, "/"));
}

std::vector<std::uint32_t> parse_action_path(std::string_view text) {
  if (text.empty()) return {0};
  std::vector<std::uint32_t> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = std::min(text.find('/', start), text.size());
    const std::string_view part = text.substr(start, end - start);
    if (part.empty() || part.size() > 9 ||
        !std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; }))
      throw std::invalid_argument(fmt::format(
          "action path '{}': step {} is '{}', not an index (write 0/0/1: the initial state's "
          "index, then one action index per step)",
          text.size() > 60 ? std::string(text.substr(0, 57)) + "..." : std::string(text),
          out.size(), part.size() > 20 ? std::string(part.substr(0, 17)) + "..." : part));
    out.push_back(static_cast<std::uint32_t>(std::stoul(std::string(part))));
    if (end == text.size()) return out;
    start = end + 1;
  }
}

std::string deadlock_persistence(const Model& m, const model::WorldState& s) {
  // The paper's configuration (every agent waiting, nothing in flight) need not last: under
  // the schemes a waiting agent may still act. Say which, and by what rule.
  std::vector<std::pair<model::Action, model::WorldState>> next;
  m.successors(s, next);
  std::erase_if(next, [&](const auto& n) { return n.second == s; });
  if (next.empty()) return "the deadlock is permanent: no agent can act (stuck)\n";
  std::string out = "the deadlock is transient: the state still moves on; next, any of:\n";
  model::StepLog log;
  for (const auto& [a, t] : next) {
    (void)m.next_state_logged(s, a, log);
    const std::vector<std::string> notes = decision_notes(log);
    out += fmt::format("  {}{}\n", model::action_text(m, s, a),
                       notes.empty() ? "" : fmt::format(" ({})", fmt::join(notes, "; ")));
  }
  return out;
}

std::string wait_for_summary(const Model& m, const model::WorldState& s) {
  std::string out;
  for (std::size_t a = 0; a < s.agents.size(); ++a) {
    const auto& g = s.agents[a];
    if (!is_waiting(g.phase)) continue;
    const auto& spec = m.world().object(g.object);
    int there = 0;
    for (const auto& other : s.agents)
      if (is_waiting(other.phase) && other.object == g.object) ++there;
    std::vector<std::string> queued;
    for (const auto& h : s.held)
      if (h.agent == a)
        queued.push_back(fmt::format("help({}) from {}", model::object_name(h.object),
                                     model::agent_name(m.world().finder(h.object))));
    out += fmt::format(
        "  {} waits at {} {}: has {} of {} agents; queued, not accepted in {}: {}\n",
        model::agent_name(static_cast<AgentId>(a)), model::object_name(g.object),
        model::cell_name(spec.at), there, spec.agents, model::paper_name(g.phase),
        queued.empty() ? std::string("none") : fmt::format("{}", fmt::join(queued, ", ")));
  }
  return out;
}

std::vector<WaitEdge> wait_for_edges(const Model& m, const model::WorldState& s) {
  std::vector<WaitEdge> edges;
  const auto waits_at = [&](AgentId a, ObjectId o) {
    return is_waiting(s.agents[a].phase) && s.agents[a].object == o;
  };
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    const auto a = static_cast<AgentId>(i);
    if (!is_waiting(s.agents[a].phase)) continue;
    const ObjectId o = s.agents[a].object;
    const AgentId finder = m.world().finder(o);
    if (finder != a) {
      if (waits_at(finder, o)) edges.push_back({a, finder, o, false});
      continue;
    }
    for (const auto& h : s.held)
      if (h.object == o && h.agent != a && is_waiting(s.agents[h.agent].phase))
        edges.push_back({a, h.agent, o, true});
  }
  return edges;
}

RecordedRun record(const Model& m, Path path) {
  return *record(m, std::move(path), [] { return false; });
}

std::optional<RecordedRun> record(const Model& m, Path path, checker::FunctionRef<bool()> stop) {
  RecordedRun run{.path = std::move(path), .logs = {}};
  run.logs.resize(run.path.actions.size());
  for (std::size_t i = 0; i < run.path.actions.size(); ++i) {
    if (stop()) return std::nullopt;
    (void)m.next_state_logged(run.path.states[i], run.path.actions[i], run.logs[i]);
  }
  return run;
}

model::MessageTally count_messages(const RecordedRun& run) {
  model::MessageTally counts{};
  for (const auto& log : run.logs)
    for (const auto& agent : log.agents)
      for (const auto& e : agent.sent) ++counts[static_cast<std::size_t>(e.kind)];
  return counts;
}

std::string messages_text(const model::MessageTally& counts) {
  std::string out;
  for (std::size_t k = 0; k < counts.size(); ++k)
    out += fmt::format("{}{} {}", out.empty() ? "" : ", ",
                       model::paper_name(static_cast<model::MessageKind>(k)), counts[k]);
  return out;
}

std::string readable_trace(const Model& m, const RecordedRun& run, const TraceHeader& header) {
  const Path& path = run.path;
  const bool sync = m.options().semantics == model::Semantics::Sync;
  const bool failure = !header.internal_error.empty();
  const bool witness = header.property.empty() && !failure;
  std::string out = failure
                        ? std::string("run to the state where sortcheck failed (internal error)")
                    : !header.heading.empty() ? header.heading
                    : witness                 ? std::string("shortest run to the finished task")
                              : fmt::format("counterexample to {}", header.property);
  if (!header.property_cite.empty()) out += fmt::format(" ({})", header.property_cite);
  out += fmt::format("\nscenario {} ({}), strategy {}, semantics {}", m.world().scenario().name,
                     header.scenario_file, m.strategies().name,
                     model::semantics_name(m.options().semantics));
  if (sync && m.options().latency > 1) out += fmt::format(", latency {}", m.options().latency);
  if (m.strategies().declares("detection"))
    out += fmt::format(", detection {}", model::variant_value(m.options().readings, "detection"));
  for (const std::string& kv : model::non_default_readings(m.options().readings))
    if (!kv.starts_with("detection=")) out += ", " + kv;
  out += fmt::format(", {} steps{}\n", path.actions.size(),
                     header.search == "bfs"    ? " (bfs: shortest)"
                     : header.search == "race" ? " (found by the race's depth-first worker: "
                                                 "not known to be the shortest)"
                                               : "");
  if (const auto coarse = model::coarse_readings(m.options().readings); !coarse.empty())
    out += fmt::format("coarse readings: {}: a run of a coarser model than the default\n",
                       fmt::join(coarse, ", "));
  out += "\n";
  out += fmt::format("initial state{}\n", sync ? " (t=0)" : "");
  full_state(out, m, path.states.front());
  std::vector<int> local_time(static_cast<std::size_t>(m.world().agent_count()), 0);
  for (std::size_t i = 0; i < path.actions.size(); ++i) {
    const auto& a = path.actions[i];
    const auto& before = path.states[i];
    const auto& after = path.states[i + 1];
    const model::StepLog& log = run.logs[i];
    std::string when;
    if (sync) {
      when = fmt::format("t={}->{}", i, i + 1);
    } else if (a.kind == model::ActionKind::Step) {
      when = fmt::format("{} local time {}", model::agent_name(a.agent), ++local_time[a.agent]);
    }
    if (header.cycle_start && *header.cycle_start == i)
      out += fmt::format("\n-- the cycle starts here: steps {}..{} return to this state --\n",
                         i + 1, path.actions.size());
    out += fmt::format("\nstep {}{}{}: {}\n", i + 1, when.empty() ? "" : "  ", when,
                       model::action_text(m, before, a));
    out += step_text(before, after, log);
  }
  out +=
      fmt::format("\nfinal state{}: {}\n", sync ? fmt::format(" (t={})", path.actions.size()) : "",
                  failure ? "internal error while expanding it: " + header.internal_error
                  : !header.final_verdict.empty() ? header.final_verdict
                  : witness                       ? std::string("task finished")
                                                  : header.property + " violated");
  full_state(out, m, path.states.back());
  if (!header.detail.empty()) out += header.detail + "\n";
  const std::string waits = wait_for_summary(m, path.states.back());
  if (!waits.empty()) out += "wait-for:\n" + waits;
  if (header.property == "deadlock") out += deadlock_persistence(m, path.states.back());
  out += fmt::format("messages sent: {}\n", messages_text(count_messages(run)));
  return out;
}

nlohmann::json readings_json(const model::Readings& r) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& v : model::variant_catalogue())
    j[std::string(v.key)] = model::variant_value(r, v.key);
  return j;
}

namespace {

[[nodiscard]] nlohmann::json cell_json(model::Cell c) { return {c.x, c.y}; }

[[nodiscard]] nlohmann::json envelope_json(const model::Envelope& e) {
  nlohmann::json j = {{"from", model::agent_name(e.from)},
                      {"to", model::agent_name(e.to)},
                      {"kind", std::string(model::paper_name(e.kind))},
                      {"text", model::message_text(e)}};
  if (e.object != model::no_object) j["object"] = model::object_name(e.object);
  if (e.kind == model::MessageKind::WillHelp) {
    j["pos"] = cell_json(e.pos);
    j["waiting"] = e.waiting;
  }
  return j;
}

[[nodiscard]] nlohmann::json envelopes_json(const std::vector<model::Envelope>& es) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& e : es) out.push_back(envelope_json(e));
  return out;
}

/// What a state is, as data: every agent, every object, the messages in flight and the
/// helps each agent holds (docs/trace.schema.json).
void state_fields(const Model& m, const model::WorldState& s, bool full, nlohmann::json& j) {
  constexpr std::string_view status[] = {"unfound", "waiting", "carried", "delivered"};
  nlohmann::json agents = nlohmann::json::array(), objects = nlohmann::json::array();
  for (std::size_t a = 0; a < s.agents.size(); ++a) {
    const auto& agent = s.agents[a];
    agents.push_back({{"id", model::agent_name(static_cast<model::AgentId>(a))},
                      {"phase", std::string(model::paper_name(agent.phase))},
                      {"cell", cell_json(agent.pos)},
                      {"object", agent.object == model::no_object
                                     ? nlohmann::json(nullptr)
                                     : nlohmann::json(model::object_name(agent.object))}});
  }
  for (std::size_t o = 0; o < s.objects.size(); ++o)
    objects.push_back({{"id", model::object_name(static_cast<model::ObjectId>(o))},
                       {"status", std::string(status[static_cast<int>(s.objects[o].status)])},
                       {"cell", cell_json(s.objects[o].pos)},
                       {"needs", m.world().object(static_cast<model::ObjectId>(o)).agents}});
  nlohmann::json held = nlohmann::json::array();
  for (const auto& h : s.held)
    held.push_back({{"agent", model::agent_name(h.agent)}, {"help", model::object_name(h.object)}});
  if (full) {
    j["agents"] = agents;
    j["objects"] = objects;
  }
  j["in_flight"] = envelopes_json(s.in_flight);
  j["queued"] = held;
  if (!full) return;
  nlohmann::json waits = nlohmann::json::array();
  for (const WaitEdge& e : wait_for_edges(m, s)) {
    const std::string on = model::agent_name(e.on), object = model::object_name(e.object);
    waits.push_back(
        {{"agent", model::agent_name(e.waiter)},
         {"on", on},
         {"object", object},
         {"why", e.holds_help ? fmt::format("{} holds help({}) unanswered", on, object)
                              : fmt::format("in {}'s group, which {} leads", object, on)}});
  }
  j["wait_for"] = waits;
}

}  // namespace

nlohmann::json state_json(const Model& m, const model::WorldState& s) {
  nlohmann::json j = nlohmann::json::object();
  state_fields(m, s, true, j);
  return j;
}

nlohmann::json scenario_json(const Model& m) {
  const auto& s = m.world().scenario();
  nlohmann::json subareas = nlohmann::json::array(), objects = nlohmann::json::array();
  for (const auto& r : s.subareas) subareas.push_back({r.x0, r.y0, r.x1, r.y1});
  for (std::size_t o = 0; o < s.objects.size(); ++o)
    objects.push_back({{"id", model::object_name(static_cast<ObjectId>(o))},
                       {"at", cell_json(s.objects[o].at)},
                       {"to", cell_json(s.objects[o].to)},
                       {"needs", s.objects[o].agents}});
  return {{"name", s.name},
          {"width", s.width},
          {"height", s.height},
          {"subareas", subareas},
          {"objects", objects}};
}

const nlohmann::json& trace_field(const nlohmann::json& j, const char* key,
                                  nlohmann::json::value_t type, const std::string& where) {
  if (!j.is_object() || !j.contains(key))
    throw MalformedTrace(fmt::format("{}: missing '{}'", where, key));
  const nlohmann::json& v = j.at(key);
  const bool ok = v.type() == type ||
                  (type == nlohmann::json::value_t::number_integer && v.is_number_unsigned());
  if (!ok) throw MalformedTrace(fmt::format("{}: '{}' has the wrong type", where, key));
  return v;
}

std::uint16_t trace_small(const nlohmann::json& j, const char* key, const std::string& where) {
  const auto v =
      trace_field(j, key, nlohmann::json::value_t::number_integer, where).get<long long>();
  if (v < 0 || v > 0xFFFF) throw MalformedTrace(fmt::format("{}: '{}' out of range", where, key));
  return static_cast<std::uint16_t>(v);
}

model::Action trace_action(const nlohmann::json& j, const std::string& where) {
  model::Action a;
  const auto kind =
      trace_field(j, "kind", nlohmann::json::value_t::string, where).get<std::string>();
  bool known = false;
  for (const auto k : {model::ActionKind::Tick, model::ActionKind::Deliver, model::ActionKind::Step,
                       model::ActionKind::Carry, model::ActionKind::Receive})
    if (model::kind_name(k) == kind) {
      a.kind = k;
      known = true;
    }
  if (!known) throw MalformedTrace(fmt::format("{}: unknown action kind '{}'", where, kind));
  a.agent = trace_small(j, "agent", where);
  a.peer = trace_small(j, "peer", where);
  for (const nlohmann::json& c : trace_field(j, "choices", nlohmann::json::value_t::array, where)) {
    if (!c.is_number_unsigned() || c.get<unsigned long long>() > 0xFFFF)
      throw MalformedTrace(where + ": choices must be small non-negative integers");
    a.choices.push_back(c.get<std::uint16_t>());
  }
  return a;
}

namespace {

/// Step `time` of the JSON trace: `a` taken in `before`, entering `after`, as `log` has it.
[[nodiscard]] nlohmann::json json_step(const Model& m, const model::WorldState& before,
                                       const model::Action& a, const model::WorldState& after,
                                       const model::StepLog& log, std::size_t time, bool full) {
  std::vector<std::uint8_t> bytes;
  m.encode(after, bytes);
  nlohmann::json sent = nlohmann::json::array(), received = nlohmann::json::array(),
                 decisions = nlohmann::json::array();
  for (std::size_t agent = 0; agent < log.agents.size(); ++agent) {
    for (const auto& e : log.agents[agent].sent) sent.push_back(envelope_json(e));
    for (const auto& e : log.agents[agent].received) received.push_back(envelope_json(e));
    for (const auto& note : log.agents[agent].notes)
      decisions.push_back({{"agent", model::agent_name(static_cast<model::AgentId>(agent))},
                           {"module", log.agents[agent].module},
                           {"note", note}});
  }
  nlohmann::json step = {
      {"action",
       {{"kind", model::kind_name(a.kind)},
        {"agent", a.agent},
        {"peer", a.peer},
        {"choices", a.choices}}},
      {"text", model::action_text(m, before, a)},
      // Sync: the time unit the step ends; async: the step's number.
      {"time", time},
      {"actor", a.kind == model::ActionKind::Tick    ? nlohmann::json("all")
                : a.kind == model::ActionKind::Carry ? nlohmann::json(model::object_name(a.agent))
                                                     : nlohmann::json(model::agent_name(a.agent))},
      {"sent", sent},
      {"received", received},
      {"decisions", decisions},
      {"state", hex(bytes)}};
  state_fields(m, after, full, step);
  return step;
}

/// The JSON trace without its steps.
[[nodiscard]] nlohmann::json json_trace_head(const Model& m, const model::WorldState& first,
                                             const TraceHeader& header, std::uint32_t initial_index,
                                             bool full) {
  std::vector<std::uint8_t> bytes;
  m.encode(first, bytes);
  nlohmann::json initial = {{"index", initial_index}, {"state", hex(bytes)}};
  state_fields(m, first, true, initial);
  const bool sync = m.options().semantics == model::Semantics::Sync;
  return {{"format", "sortcheck-trace"},
          {"version", trace_version},
          {"scenario", {{"file", header.scenario_file}, {"toml", header.scenario_text}}},
          {"strategy", m.strategies().name},
          {"semantics", model::semantics_name(m.options().semantics)},
          {"time", sync ? "time units" : "steps"},
          {"detail", full ? "full" : "compact"},
          {"latency", m.options().latency},
          {"detection", model::variant_value(m.options().readings, "detection")},
          {"readings", readings_json(m.options().readings)},
          {"monitors", m.options().monitors},
          {"inbox_capacity", m.world().inbox_capacity()},
          {"property", header.property},
          {"initial", initial}};
}

}  // namespace

nlohmann::json json_trace(const Model& m, const RecordedRun& run, const TraceHeader& header,
                          std::uint32_t initial_index, bool full) {
  const Path& path = run.path;
  nlohmann::json trace = json_trace_head(m, path.states.front(), header, initial_index, full);
  nlohmann::json& steps = trace["steps"] = nlohmann::json::array();
  for (std::size_t i = 0; i < path.actions.size(); ++i)
    steps.push_back(json_step(m, path.states[i], path.actions[i], path.states[i + 1], run.logs[i],
                              i + 1, full));
  return trace;
}

bool stream_json_trace(const Model& m, model::WorldState state,
                       std::span<const model::Action> actions, const TraceHeader& header,
                       std::uint32_t initial_index, bool full,
                       checker::FunctionRef<bool(std::string_view)> sink) {
  // The head's keys, then "steps" last, one step a line: the same JSON as json_trace's.
  std::string text = json_trace_head(m, state, header, initial_index, full).dump();
  text.back() = ',';
  text += "\"steps\":[";
  model::StepLog log;
  for (std::size_t i = 0; i < actions.size(); ++i) {
    if (!m.legal_successor(state, actions[i]))
      throw std::logic_error(fmt::format("step {} of the run does not replay", i + 1));
    model::WorldState next = m.next_state_logged(state, actions[i], log);
    text += i == 0 ? "\n" : ",\n";
    text += json_step(m, state, actions[i], next, log, i + 1, full).dump();
    if (!sink(text)) return false;
    text.clear();
    state = std::move(next);
  }
  text += "]}\n";
  return sink(text);
}

}  // namespace sortcheck::cli
