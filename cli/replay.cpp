#include <fmt/format.h>

#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "checker/path.hpp"
#include "cli/commands.hpp"
#include "cli/files.hpp"
#include "cli/html_view.hpp"
#include "cli/msc.hpp"
#include "cli/trace.hpp"
#include "config/run_config.hpp"
#include "config/scenario_file.hpp"
#include "model/format.hpp"
#include "model/strategies/registry.hpp"
#include "properties/catalogue.hpp"

namespace sortcheck::cli {

namespace {

using nlohmann::json;

/// The trace file is not a usable trace (exit 2).
using Malformed = MalformedTrace;
/// A bad request, not a bad file (exit 2).
struct Unusable : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// The trace is well-formed but a step is not a legal transition (exit 1).
struct Illegal : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[nodiscard]] const json& field(const json& j, const char* key, json::value_t type,
                                const std::string& where) {
  return trace_field(j, key, type, where);
}

[[nodiscard]] std::string hex_of(const Model& m, const model::WorldState& s) {
  std::vector<std::uint8_t> bytes;
  m.encode(s, bytes);
  std::string out;
  for (const std::uint8_t b : bytes) out += fmt::format("{:02x}", b);
  return out;
}

[[nodiscard]] int replay(const std::string& file, std::ostream& out,
                         std::span<const model::StrategyTable> extra, const std::string& under,
                         const ReplayDrawings& draw) {
  check_outputs({{"--msc", draw.msc_file}, {"--html", draw.html_file}}, {file});
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Malformed("cannot open the trace file");
  json root;
  try {
    root = json::parse(in);
  } catch (const json::parse_error& e) {
    // The readable trace (`check --trace`) is the likeliest mistake: name it.
    in.clear();
    in.seekg(0);
    std::string first;
    std::getline(in, first);
    for (const char* heading : {"counterexample to ", "shortest run to ", "run to the state "})
      if (first.starts_with(heading))
        throw Malformed(
            "this is a readable trace (check --trace); replay reads the JSON one that "
            "check --trace-json writes");
    throw Malformed(fmt::format("not JSON: {}", e.what()));
  }
  if (field(root, "format", json::value_t::string, "trace").get<std::string>() != "sortcheck-trace")
    throw Malformed("not a sortcheck trace");
  if (const auto version =
          field(root, "version", json::value_t::number_integer, "trace").get<long long>();
      version != trace_version)
    throw Malformed(version == 1
                        ? "a trace of version 1, whose states are encoded as this "
                          "version no longer does: write it again with check"
                        : fmt::format("not a sortcheck trace of version {}", trace_version));
  const json& scenario = field(root, "scenario", json::value_t::object, "trace");
  const auto scenario_file =
      field(scenario, "file", json::value_t::string, "scenario").get<std::string>();
  const auto text = field(scenario, "toml", json::value_t::string, "scenario").get<std::string>();
  model::Scenario sc =
      config::parse_scenario(text, fmt::format("{} (scenario {})", file, scenario_file));
  const auto capacity =
      field(root, "inbox_capacity", json::value_t::number_integer, "trace").get<long long>();
  if (capacity < 1 || capacity > 1'000'000) throw Malformed("trace: inbox_capacity out of range");
  const auto strategy_name =
      field(root, "strategy", json::value_t::string, "trace").get<std::string>();
  const auto latency =
      field(root, "latency", json::value_t::number_integer, "trace").get<long long>();
  if (latency < 1 || latency > 255) throw Malformed("trace: latency out of range");
  config::RunSettings settings{
      .strategy = strategy_name,
      .semantics = field(root, "semantics", json::value_t::string, "trace").get<std::string>(),
      .latency = static_cast<int>(latency),
      .monitors = root.contains("monitors") &&
                  field(root, "monitors", json::value_t::boolean, "trace").get<bool>(),
      .inbox_capacity = static_cast<int>(capacity)};
  // Optional: traces written before detection modes existed have none.
  if (root.contains("detection"))
    settings.detection =
        field(root, "detection", json::value_t::string, "trace").get<std::string>();
  // Optional: traces written before readings were named ran under the defaults.
  if (root.contains("readings"))
    for (const auto& [key, value] :
         field(root, "readings", json::value_t::object, "trace").items()) {
      if (!value.is_string())
        throw Malformed(fmt::format("trace: readings.{} must be a string", key));
      if (key == "detection" && value.get<std::string>() != settings.detection)
        throw Malformed("trace: detection and readings.detection differ");
      settings.variants.push_back(key + "=" + value.get<std::string>());
    }
  // The recorded property, re-judged below; its claim decides the monitors the model keeps.
  if (root.contains("property") && !root["property"].is_null() && !root["property"].is_string())
    throw Malformed("trace: 'property' has the wrong type");
  const std::string property = root.contains("property") && root["property"].is_string()
                                   ? root["property"].get<std::string>()
                                   : std::string();
  if (!property.empty() && properties::find(property) == nullptr)
    throw Malformed(fmt::format("trace: unknown property '{}'", property));
  if (!property.empty()) settings.properties = std::string(properties::group_of(property));
  // --strategy X: the same schedule under another set (Lin & Hsu §4: does the scheme
  // remove this counterexample?).
  if (!under.empty()) {
    try {
      settings.strategy = config::strategy_named(under, extra).name;
    } catch (const config::ConfigError& e) {
      throw Unusable(std::string("--strategy: ") + e.what());
    }
    if (!config::strategy_named(under, extra).declares("detection")) {
      // Detection's reading only.
      settings.detection = "timeout";
      std::erase_if(settings.variants,
                    [](const std::string& kv) { return kv.starts_with("detection="); });
    }
  }
  const config::RunConfig config = [&] {
    try {
      return config::configure(std::move(sc), settings, extra);
    } catch (const config::ConfigError& e) {
      throw Malformed(std::string("trace: ") + e.what());
    }
  }();
  const Model m = config.build();

  const json& initial = field(root, "initial", json::value_t::object, "trace");
  std::vector<model::WorldState> starts;
  m.init_states(starts);
  const auto index = trace_small(initial, "index", "initial");
  if (index >= starts.size())
    throw Illegal(fmt::format("initial: there is no initial state {}", index));
  Path path;
  path.states.push_back(starts[index]);
  if (field(initial, "state", json::value_t::string, "initial").get<std::string>() !=
      hex_of(m, starts[index]))
    throw Illegal("initial: the recorded state is not the model's initial state");
  const json& steps = field(root, "steps", json::value_t::array, "trace");
  std::optional<std::size_t> diverges, differs;  // Under another set: where it parts.
  std::string diverging_action;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const std::string where = fmt::format("step {}", i + 1);
    const model::Action a =
        trace_action(field(steps[i], "action", json::value_t::object, where), where);
    auto next = m.legal_successor(path.states.back(), a);
    if (!next && !under.empty()) {
      diverges = i + 1;
      diverging_action = model::action_text(m, path.states.back(), a);
      break;
    }
    if (!next)
      throw Illegal(fmt::format("{}: '{}' is not a legal transition here", where,
                                model::action_text(m, path.states.back(), a)));
    path.states.push_back(std::move(*next));
    path.actions.push_back(a);
    if (field(steps[i], "state", json::value_t::string, where).get<std::string>() !=
        hex_of(m, path.states.back())) {
      if (under.empty())
        throw Illegal(where + ": the recorded state differs from the model's successor");
      if (!differs) differs = i + 1;
    }
  }
  const auto* p = properties::find(property);
  std::optional<bool> still;
  if (p != nullptr) still = properties::fails_at(m, *p, path.states.back());
  const RecordedRun run = record(m, path);
  TraceHeader header{.scenario_file = scenario_file,
                     .scenario_text = text,
                     .property = property,
                     .property_cite = p != nullptr ? std::string(p->cite) : std::string(),
                     .search = ""};
  // Under another set the run is a schedule replayed, not a counterexample: say what it shows.
  const bool carries_over = !diverges && still.value_or(false);
  if (!under.empty()) {
    const std::string recorded =
        property.empty() ? "a run" : fmt::format("a counterexample to {}", property);
    header.heading = fmt::format("the schedule of {} under {}, replayed under {}", recorded,
                                 strategy_name, under);
    header.property_cite.clear();
    header.final_verdict =
        diverges
            ? fmt::format("the replay stops: step {} is not enabled under {}", *diverges, under)
        : property.empty() ? std::string("the schedule replayed")
        : carries_over     ? fmt::format("{} still violated", property)
                           : fmt::format("{} not violated", property);
  }
  if (under.empty()) {
    // Nothing in the file is taken on trust: it must be the trace of the run it replays.
    const bool full = !root.contains("detail") || root["detail"] != "compact";
    const json again = json_trace(m, run, header, index, full);
    const json patch = json::diff(root, again);
    if (!patch.empty()) {
      const json::json_pointer at(patch.front()["path"].get<std::string>());
      const auto shown = [](const json& j) {
        std::string s = j.dump();
        return s.size() > 80 ? s.substr(0, 77) + "..." : s;
      };
      throw Illegal(fmt::format("{} differs from the replayed run: the file has {}, the run {}",
                                at.to_string(), root.contains(at) ? shown(root.at(at)) : "nothing",
                                again.contains(at) ? shown(again.at(at)) : "nothing"));
    }
  }
  out << readable_trace(m, run, header);
  if (!draw.msc_file.empty() || !draw.html_file.empty()) {
    const std::string title =
        fmt::format("{}: {}, {}", m.world().scenario().name,
                    header.heading.empty() ? "replayed trace of " + strategy_name : header.heading,
                    config::semantics_name(m.options().semantics));
    const std::string chart = msc_svg(m, run, title);
    if (!draw.msc_file.empty()) write_file(draw.msc_file, chart);
    if (!draw.html_file.empty())
      write_file(draw.html_file,
                 html_view(m, json_trace(m, run, header, index, true), chart, title));
  }
  if (!under.empty()) {
    out << fmt::format("replay under {}: the schedule recorded under {}", under, strategy_name);
    if (diverges)
      out << fmt::format(" diverges at step {}: '{}' is not enabled under {}; {} steps replayed\n",
                         *diverges, diverging_action, under, path.actions.size());
    else
      out << fmt::format(" replays, all {} steps{}\n", path.actions.size(),
                         differs ? fmt::format(", its states differing from step {} on", *differs)
                                 : std::string(", through the same states"));
    if (!property.empty() && still)
      out << fmt::format("replay under {}: the final state {} {}\n", under,
                         *still ? "still violates" : "does not violate", property);
    // docs/cli-extensions.md "sortcheck replay": 0 the counterexample carries over, 1 not.
    out << fmt::format("result: the counterexample {} to {} (exit {})\n",
                       carries_over ? "carries over" : "does not carry over", under,
                       carries_over ? exit_holds : exit_replay_differs);
    return carries_over ? exit_holds : exit_replay_differs;
  }
  out << fmt::format("replay: ok, {} steps, every one a legal transition\n", path.actions.size());
  // cli.md: a run that does not show what the file claims is exit 1.
  if (!property.empty() && still && !*still)
    throw Illegal(fmt::format("the final state does not violate {}, as the file claims", property));
  return exit_holds;
}

}  // namespace

int run_replay(const std::string& trace_json, std::ostream& out, std::ostream& err,
               std::span<const model::StrategyTable> extra, const std::string& under,
               const ReplayDrawings& draw) {
  try {
    return replay(trace_json, out, extra, under, draw);
  } catch (const Illegal& e) {
    err << fmt::format("sortcheck: {}: replay failed: {}\n", trace_json, e.what());
    return exit_violated;
  } catch (const Unusable& e) {
    err << fmt::format("sortcheck: {}\n", e.what());
  } catch (const Malformed& e) {
    err << fmt::format("sortcheck: {}: malformed trace: {}\n", trace_json, e.what());
  } catch (const config::ConfigError& e) {  // An output that cannot be written.
    err << fmt::format("sortcheck: {}\n", e.what());
  } catch (const config::ScenarioError& e) {
    err << fmt::format("sortcheck: {}\n", e.what());
  } catch (const std::invalid_argument& e) {
    err << fmt::format("sortcheck: {}: {}\n", trace_json, e.what());
  } catch (const nlohmann::json::exception& e) {
    err << fmt::format("sortcheck: {}: malformed trace: {}\n", trace_json, e.what());
  }
  return exit_usage;
}

}  // namespace sortcheck::cli
