#pragma once
/// Loads the examples/ scenarios and checks them as the CLI does.

#include <string>

#include "checker/explorer.hpp"
#include "config/run_config.hpp"
#include "config/scenario_file.hpp"
#include "model/object_sorting_model.hpp"
#include "model/strategies/registry.hpp"
#include "properties/catalogue.hpp"

namespace sortcheck::testing {

using model::ObjectSortingModel;
using model::Semantics;

[[nodiscard]] inline std::string example_path(const std::string& name) {
  return std::string(SORTCHECK_EXAMPLES_DIR) + "/" + name + ".toml";
}

[[nodiscard]] inline ObjectSortingModel example_model(const std::string& name, Semantics semantics,
                                                      const model::StrategyTable& strategy,
                                                      int latency = 1, int inbox_capacity = 0) {
  return config::configure(config::load_scenario(example_path(name)), strategy,
                           {.semantics = config::semantics_name(semantics),
                            .latency = latency,
                            .inbox_capacity = inbox_capacity})
      .build();
}

[[nodiscard]] inline checker::CheckResult check(const ObjectSortingModel& m,
                                                const std::string& properties,
                                                checker::CheckOptions options = {}) {
  const auto selection = properties::select(properties, m.options().semantics);
  return checker::explore(m, std::span<const properties::Property>(selection.properties), options);
}

}  // namespace sortcheck::testing
