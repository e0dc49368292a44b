#pragma once
/// The `sweep` command: every scenario of a family, or a sample of them, under every
/// strategy set and property, summarised as a matrix (docs/cli-extensions.md "Families").

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "checker/options.hpp"

namespace sortcheck::cli {

struct SweepRequest {
  std::string family;
  std::string out_dir = "sweep-out";  ///< Where the smallest failing scenarios are written.
  bool json = false;
  bool progress = true;
  unsigned threads = 0;  ///< Checks run at once, each on one thread; 0 = all cores.
  /// Overrides of the family file's values; empty or unset keeps the file's.
  std::vector<std::string> strategies, properties;
  std::optional<std::string> semantics;
  std::optional<int> latency;
  std::optional<double> time_limit;
  std::optional<std::uint64_t> max_states, sample, seed;
  /// `--reduce`, as `check` takes it; unset, the same default (config::RunSettings::reduce).
  std::optional<checker::Reduction> reduce;
};

/// Exit status as `check`: 0 all hold, 1 some cell violated, 3 some incomplete, 2 bad input.
[[nodiscard]] int run_sweep(const SweepRequest& request, std::ostream& out, std::ostream& err);

}  // namespace sortcheck::cli
