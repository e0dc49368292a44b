/// sortcheck-mpi: `sortcheck check` with the distributed exact search, one rank per process
/// (docs/distributed.md). `mpirun -np R sortcheck-mpi check SCENARIO [options]`.
///
/// Every rank parses the same command line and runs the same `run_check`, so that they
/// take the same branches and meet at the same collectives; rank 0 alone prints and writes
/// files, the others write to a null stream. Rank 0's summary, trace and exit status are
/// `sortcheck check`'s.

#include <CLI/CLI.hpp>
#include <array>
#include <csignal>
#include <cstdint>
#include <exception>
#include <iostream>
#include <ostream>

#include "checker/bounds.hpp"
#include "checker/distributed_explorer.hpp"
#include "checker/mpi/mpi_transport.hpp"
#include "cli/check_command.hpp"
#include "cli/commands.hpp"
#include "cli/files.hpp"
#include "cli/suggest.hpp"

namespace {

using namespace sortcheck;

/// What the distributed search does not do, refused on every rank alike (exit 2). Returns
/// the message, or "" if the request can run.
[[nodiscard]] std::string refused(const cli::CheckRequest& req) {
  // run_check's own refusal, made before rank 0 alone keeps its output paths.
  if (req.run.strategy == "all" &&
      (!req.trace_file.empty() || !req.trace_json_file.empty() || !req.graph_file.empty() ||
       !req.msc_file.empty() || !req.html_file.empty() || req.witness))
    return "--strategy all prints one comparison table; name one set for its trace, graph, "
           "chart or witness";
  if (req.audit) return "--audit is not distributed: run sortcheck check --audit";
  if (req.run.search != "bfs") return "--search dfs: the distributed search is breadth-first";
  if (req.run.threads != 1)
    return "--threads: sortcheck-mpi runs one thread per rank; start more ranks instead";
  if (req.run.race != config::RunSettings{}.race)
    return "--race: the counterexample race runs beside a multi-threaded search, and "
           "sortcheck-mpi runs one thread per rank (use sortcheck check --threads 2)";
  if (!req.checkpoint_file.empty() || !req.resume_file.empty())
    return "--checkpoint and --resume are not distributed: use sortcheck check";
  if (!req.graph_file.empty())
    return "--graph needs the whole graph in one process: use sortcheck check";
  if (req.run.store != "exact" || req.run.swarm != 0)
    return "--store and --swarm are not distributed: the approximate searches run in one "
           "process (sortcheck check; docs/approximate.md)";
  return "";
}

/// Rank 0 checks its output paths first, as `run_check` will: a refusal there must end
/// every rank, not leave the others waiting in the search.
[[nodiscard]] std::string outputs_refused(const cli::CheckRequest& req) {
  try {
    cli::check_outputs({{"--trace", req.trace_file},
                        {"--trace-json", req.trace_json_file},
                        {"--msc", req.msc_file},
                        {"--html", req.html_file}},
                       {req.scenario});
  } catch (const cli::UsageError& e) {
    return e.what();
  }
  return "";
}

int run(checker::mpi::Session& session, int argc, char** argv) {
  const bool lead = session.rank() == 0;
  std::ostream null_stream(nullptr);  // Writes go nowhere (and set badbit, unread).
  std::ostream& out = lead ? std::cout : null_stream;
  std::ostream& err = lead ? std::cerr : null_stream;

  CLI::App app;
  cli::CheckRequest req;
  bool quiet = false;
  cli::describe_mpi_command_line(app, req, quiet);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const bool usage = e.get_exit_code() != 0;
    if (!lead) return usage ? cli::exit_usage : 0;
    if (!usage) return app.exit(e);  // --help, --version
    return cli::report_parse_error(app, e, "sortcheck-mpi",
                                   std::vector<std::string>(argv + 1, argv + argc), std::cerr);
  }

  checker::mpi::MpiTransport net(session);
  std::string why = refused(req);  // The same on every rank: they parsed the same line.
  if (why.empty() && lead) why = outputs_refused(req);
  if (net.any(!why.empty())) {  // Rank 0's paths are the only ones written.
    if (lead) std::cerr << "sortcheck-mpi: " << why << "\n";
    return cli::exit_usage;
  }
  if (!lead) {
    req.trace_file = req.trace_json_file = req.graph_file = req.msc_file = req.html_file = "";
    req.checkpoint_file = "";
    // No trace on stdout either: a violation's trace goes to `out`, the null stream.
  }
  req.progress = lead && !quiet;
  req.explorer = [&net](const model::ObjectSortingModel& m,
                        std::span<const properties::Property> props,
                        const checker::CheckOptions& options) {
    for (const auto& p : props)
      if (p.expectation == checker::Expectation::Terminates)
        throw cli::UsageError(
            "--property termination needs the whole state graph in one process: use "
            "sortcheck check, or leave termination out");
    // The model's exceptions are agreed on by every rank (an internal-error result). What
    // escapes the search was raised on this rank alone, between collectives (a store that
    // cannot grow, a message cut short): the others would wait for it, so all end here.
    try {
      return checker::explore_distributed(m, props, options, net);
    } catch (const std::exception& e) {
      std::cerr << "sortcheck-mpi: rank " << net.rank()
                << ": internal error in the search: " << e.what() << "\n";
      checker::mpi::Session::abort(cli::exit_internal);
    }
  };
  if (lead) std::cerr << "note: sortcheck-mpi: " << session.size() << " ranks\n";
  int status = cli::run_check(req, out, err);
  if (lead && !cli::flush_stdout()) {
    std::cerr << "sortcheck-mpi: cannot write standard output\n";
    status = cli::exit_usage;
  }
  // Rank 0's status everywhere: it alone writes, so it alone can fail to (exit 2 after a
  // verdict), and mpirun reports the first non-zero status of any rank.
  std::array<std::uint64_t, 1> shared{static_cast<std::uint64_t>(status)};
  net.broadcast(0, shared);
  return static_cast<int>(shared[0]);
}

}  // namespace

int main(int argc, char** argv) {
  checker::mpi::Session session(argc, argv);
  checker::catch_interrupts();    // SIGINT, SIGTERM: every rank ends incomplete at a round's end.
  std::signal(SIGXFSZ, SIG_IGN);  // A file-size limit: the write fails, and is reported.
  try {
    const int status = run(session, argc, argv);
    session.barrier();  // Every rank leaves run() on the same path.
    return status;
  } catch (const std::exception& e) {
    // One rank alone, outside run_check (which reports the rest): the others would wait for
    // it at the next collective. Bad input is refused before the search, on every rank alike.
    std::cerr << "sortcheck-mpi: rank " << session.rank() << ": internal error: " << e.what()
              << "\n";
    checker::mpi::Session::abort(cli::exit_internal);
  }
}
