#include "cli/api.hpp"

#include <fmt/format.h>

#include <sstream>

#include "cli/execute.hpp"
#include "cli/trace.hpp"
#include "config/run_config.hpp"
#include "config/scenario_file.hpp"
#include "properties/catalogue.hpp"

namespace sortcheck {

using cli::Execution;
using cli::execute;

model::Scenario load_scenario(const std::string& path) { return config::load_scenario(path); }

Report check(const Check& c) {
  model::Scenario scenario = c.scenario;
  scenario.readings = c.readings;
  const config::RunConfig run = config::configure(std::move(scenario), c.strategy,
                                                  {.semantics = config::semantics_name(c.semantics),
                                                   .latency = c.latency,
                                                   .properties = c.properties,
                                                   .max_states = c.max_states,
                                                   .time_limit = c.time_limit_seconds,
                                                   .memory_limit_mb = c.memory_limit_mb,
                                                   .store = c.store,
                                                   .bits = c.bits,
                                                   .swarm = c.swarm,
                                                   .seed = c.seed,
                                                   .reduce = c.reduce});
  const model::ObjectSortingModel m = run.build();
  std::ostringstream notes;  // An audit's; the API runs none.
  Execution e = execute(m, run, {}, notes);
  const auto& result = e.result;
  Report r{.verdict = result.verdict,
           .property = result.property,
           .states = result.stats.states,
           .transitions = result.stats.transitions,
           .reduction = e.options.reduce,
           .approximation = result.approximation};
  if (e.run && !e.failed_inside()) {
    const auto* p = properties::find(result.property);
    r.trace = cli::readable_trace(m, *e.run,
                                  {.scenario_file = c.scenario.name,
                                   .property = result.property,
                                   .property_cite = p != nullptr ? std::string(p->cite) : "",
                                   .search = e.search_name(),
                                   .cycle_start = result.cycle_start,
                                   .detail = result.detail});
    r.run = std::move(e.run->path);
  }
  r.summary =
      fmt::format("{} under {}: {}{}, {} states", c.scenario.name, c.strategy.name,
                  checker::verdict_name(result.verdict),
                  result.property.empty() ? "" : " (" + result.property + ")", result.stats.states);
  if (result.verdict == Verdict::Incomplete)
    r.summary += fmt::format(", stopped by {}", checker::stop_name(result.stop));
  return r;
}

}  // namespace sortcheck
