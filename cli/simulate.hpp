#pragma once
/// The `simulate` command (docs/cli-extensions.md "sortcheck simulate"): seeded random runs
/// of a scenario, or of fresh scenarios drawn from a random family, checking properties
/// along each run, as Lin & Hsu §5 measured the protocol at scale.

#include <cstdint>
#include <iosfwd>
#include <span>
#include <string>
#include <vector>

#include "model/strategies/strategy_set.hpp"

namespace sortcheck::cli {

struct SimulateRequest {
  std::string input;  ///< A scenario file, or a random family ([generate]).
  std::vector<std::string> strategies{"base"};  ///< Set names, or "all".
  std::string semantics = "sync";
  int latency = 1;
  std::vector<std::string> variants;  ///< KEY=VALUE, over the file's [variants].
  std::string properties = "safety,stuck";
  std::uint64_t runs = 100;  ///< Per point of the family (per scenario).
  std::uint64_t seed = 1;
  /// "common": every set draws a case's run from the same random stream, so sets that act
  /// alike run alike (common random numbers); "independent": each set from its own.
  std::string draws = "common";
  unsigned threads = 0;                  ///< 0 = all cores. The output does not depend on it.
  std::uint64_t max_steps = 1'000'000;   ///< Per run; a run cut there has no verdict.
  std::string csv_file;                  ///< "" = none; else one row per run.
  std::string out_dir = "simulate-out";  ///< Traces of violating runs (and their scenarios).
  std::uint64_t max_traces = 10;         ///< Traces written: the first violating runs.
  /// Bytes the traces (and their drawn scenarios) may take in --out, all together: the
  /// first trace that would pass it is not written, and none after it.
  std::uint64_t max_trace_bytes = 64'000'000;
  double time_limit =
      0;  ///< Seconds for the whole command, 0 = none: runs not begun by then are not run.
  bool json = false;
  bool progress = true;
};

/// Exit status as `check`: 1 if a run violated a property, else 3 if a run was cut by
/// --max-steps, else 0; 2 for bad input. `extra` adds strategy sets to the registry's, by
/// name (tests simulate sets broken on purpose).
[[nodiscard]] int run_simulate(const SimulateRequest& request, std::ostream& out, std::ostream& err,
                               std::span<const model::StrategyTable> extra = {});

/// `sortcheck generate`: `count` scenarios drawn from the random family at `input` (each
/// point), written as scenario files into `out_dir`, each named by its point and index.
struct GenerateRequest {
  std::string input;
  std::uint64_t count = 1;
  std::uint64_t seed = 1;
  std::string out_dir = "generated";
};
[[nodiscard]] int run_generate(const GenerateRequest& request, std::ostream& out,
                               std::ostream& err);

}  // namespace sortcheck::cli
