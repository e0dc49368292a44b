#include "cli/api.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "checker/explorer.hpp"
#include "cli/trace.hpp"
#include "config/run_config.hpp"
#include "config/scenario_file.hpp"
#include "properties/catalogue.hpp"

namespace sortcheck {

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
  const auto result = checker::explore(m, run.properties(), run.search);
  Report r{.verdict = result.verdict,
           .property = result.property,
           .states = result.stats.states,
           .transitions = result.stats.transitions,
           .reduction = run.search.reduce,
           .approximation = result.approximation};
  const bool violated = result.verdict == Verdict::Violated;
  if (const auto& indices = violated ? result.path : result.end_path; !indices.empty()) {
    std::string why;
    r.run = checker::replay_indices(m, indices, &why);
    if (!r.run) throw std::logic_error("explored run does not replay: " + why);
    const auto* p = properties::find(result.property);
    r.trace = cli::readable_trace(m, cli::record(m, *r.run),
                                  {.scenario_file = c.scenario.name,
                                   .property = result.property,
                                   .property_cite = p != nullptr ? std::string(p->cite) : "",
                                   .search = checker::order_name(run.search.order),
                                   .cycle_start = result.cycle_start,
                                   .detail = result.detail});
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
