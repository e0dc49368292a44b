/// The reduction is decided once, by config::configure(): `check`, `sweep`, the C++ API
/// and `sortcheck-mpi` pick the same one for the same settings (issue 21).

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/api.hpp"
#include "model/strategies/registry.hpp"
#include "tests/cli/binary.hpp"

namespace sortcheck::cli::testing {
namespace {

const std::string scenario = SORTCHECK_TEST_DATA_DIR "/two-objects-one-finder.toml";

/// One set of settings, and the reduction they must give everywhere.
struct Settings {
  std::string semantics, properties;
  std::optional<std::string> reduce;  ///< `--reduce`, if given.
  std::string expected;               ///< none|por
};

const std::vector<Settings> cases = {
    {"async", "safety,stuck", std::nullopt, "por"},
    {"async", "safety,stuck", "none", "none"},
    {"async", "safety,stuck", "por", "por"},
    {"async", "safety,stuck,termination", std::nullopt, "por"},
    {"sync", "safety,stuck", std::nullopt, "none"},
};

std::vector<std::string> flags(const Settings& s) {
  std::vector<std::string> f{"--semantics", s.semantics, "--property",
                             s.properties,  "--json",    "--quiet"};
  if (s.reduce) f.insert(f.end(), {"--reduce", *s.reduce});
  return f;
}

TEST(ReductionChoice, CheckSweepAndTheApiPickTheSameReduction) {
  // The scenario's own layout as a family (one object of need 2 anywhere), under base.
  const std::string family = SORTCHECK_DATA_DIR "/columns-family.toml";
  for (const Settings& s : cases) {
    const std::string where =
        s.semantics + " " + s.properties + " --reduce " + s.reduce.value_or("(default)");
    std::vector<std::string> args{"check", scenario};
    for (const auto& f : flags(s)) args.push_back(f);
    const testing::Run checked = run(args);
    ASSERT_NE(checked.exit, 2) << where << "\n" << checked.err;
    EXPECT_EQ(last_line_json(checked.out).at("reduction"), s.expected) << where;

    std::vector<std::string> sweep_args{
        "sweep", family, "--out", (temp_dir() / "sweep").string(), "--strategy", "base"};
    for (const auto& f : flags(s)) sweep_args.push_back(f);
    const testing::Run sweep = run(sweep_args);
    ASSERT_NE(sweep.exit, 2) << where << "\n" << sweep.err;
    const auto summary = last_line_json(sweep.out);  // Outlives the loop over its cells.
    for (const auto& cell : summary.at("cells"))
      EXPECT_EQ(cell.at("reduction"), s.expected) << where;

    Check c{.scenario = load_scenario(scenario),
            .strategy = model::AllStrategySets::tables[0],
            .semantics = s.semantics == "async" ? model::Semantics::Async : model::Semantics::Sync,
            .properties = s.properties};
    if (s.reduce)
      c.reduce = *s.reduce == "por" ? checker::Reduction::Por : checker::Reduction::None;
    EXPECT_EQ(checker::reduction_name(sortcheck::check(c).reduction), s.expected) << where;
  }
}

TEST(ReductionChoice, SortcheckMpiPicksTheSameReductionAsCheck) {
#ifndef SORTCHECK_MPI_BINARY
  GTEST_SKIP() << "sortcheck-mpi is not built (no MPI found)";
#else
  if (::geteuid() == 0 && std::getenv("OMPI_ALLOW_RUN_AS_ROOT") == nullptr)
    GTEST_SKIP() << "as root, Open MPI needs OMPI_ALLOW_RUN_AS_ROOT (.ci/run exports it)";
  for (const Settings& s : cases) {
    if (s.properties.find("termination") != std::string::npos) continue;  // Not distributed.
    // Open MPI leaks at MPI_Finalize (tests/mpi/CMakeLists.txt): no leak check on ranks.
    std::string command =
        "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 timeout 120 mpirun --oversubscribe -np 2 "
        "'" SORTCHECK_MPI_BINARY "' check '" +
        scenario + "'";
    for (const auto& f : flags(s)) command += " " + f;
    command += " 2>/dev/null </dev/null";
    const std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(command.c_str(), "r"), ::pclose);
    ASSERT_NE(pipe, nullptr);
    std::string out;
    std::array<char, 4096> chunk{};
    while (const std::size_t n = std::fread(chunk.data(), 1, chunk.size(), pipe.get()))
      out.append(chunk.data(), n);
    ASSERT_FALSE(out.empty()) << command;
    EXPECT_EQ(last_line_json(out).at("reduction"), s.expected) << command;
  }
#endif
}

}  // namespace
}  // namespace sortcheck::cli::testing
