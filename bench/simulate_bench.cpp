/// Random runs at the scale of Lin & Hsu §5: one whole run (a fresh 100 x 100 scenario with
/// N agents and M objects, properties `safety,stuck` checked in every state), timed per run.
/// Counters: time units to finish, and agent-steps per second.

#include <benchmark/benchmark.h>

#include <cstdint>

#include "checker/simulator.hpp"
#include "config/run_config.hpp"
#include "model/generator.hpp"
#include "model/object_sorting_model.hpp"
#include "model/strategies/registry.hpp"
#include "properties/catalogue.hpp"

namespace {

using namespace sortcheck;

/// Args: N, M, strategy index in the registry.
void BM_SimulateRun(benchmark::State& state) {
  const auto agents = static_cast<int>(state.range(0));
  const auto objects = static_cast<int>(state.range(1));
  const model::StrategyTable strategy =
      model::AllStrategySets::tables[static_cast<std::size_t>(state.range(2))];
  const model::GenerateSpec spec{.agents = agents, .objects = objects};
  checker::Random first(1, 0);
  // As `simulate` runs it: one configuration, a model per drawn scenario.
  const config::RunConfig config = config::configure(model::generate_scenario(spec, first),
                                                     strategy, {.properties = "safety,stuck"});
  std::uint64_t run = 0, units = 0, finished = 0;
  for (auto _ : state) {
    // A new scenario every iteration, drawn outside the timed part.
    state.PauseTiming();
    checker::Random draw(1, 2 * run);
    const model::ObjectSortingModel m = config.build(model::generate_scenario(spec, draw));
    checker::Random rng(1, 2 * run + 1);
    state.ResumeTiming();
    const auto result = checker::random_run(
        m, config.properties(), {.max_steps = 1'000'000}, rng,
        [&](model::WorldState& s, checker::Random& g, model::Action& a) {
          return m.random_step(s, g, a);
        },
        [](const model::WorldState&) {});
    units += result.actions.size();
    finished += result.end == checker::RunEnd::Finished ? 1 : 0;
    ++run;
  }
  state.SetLabel(std::string(strategy.name));
  state.counters["time_units"] =
      benchmark::Counter(static_cast<double>(units) / static_cast<double>(run));
  state.counters["finished_share"] =
      benchmark::Counter(static_cast<double>(finished) / static_cast<double>(run));
  state.counters["agent_steps_per_second"] =
      benchmark::Counter(static_cast<double>(units) * agents, benchmark::Counter::kIsRate);
}

// The paper's largest case (N = 50, M = 200) under the two schemes it compares (§5), and a
// mid-grid point.
BENCHMARK(BM_SimulateRun)
    ->Args({50, 200, 1})
    ->Args({50, 200, 2})
    ->Args({10, 100, 1})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

}  // namespace
