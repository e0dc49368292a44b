#include "cli/execute.hpp"

#include <fmt/format.h>

#include <ostream>
#include <stdexcept>

#include "checker/explorer.hpp"
#include "checker/path.hpp"
#include "properties/catalogue.hpp"

namespace sortcheck::cli {

namespace {

/// --audit: the same search without reduction; their verdicts must agree wherever both
/// searches are complete (docs/reduction.md "Audit").
void audit(const model::ObjectSortingModel& m, const config::RunConfig& c,
           checker::CheckOptions options, const Explorer& explorer, Execution& e,
           std::ostream& err) {
  if (!e.result.stats.reduced) {
    err << "note: --audit: no reduction ran, nothing to compare\n";
    return;
  }
  options.reduce = checker::Reduction::None;
  options.race_seconds = 0;  // The plain exhaustive search: the shortest, if any.
  options.graph = nullptr;
  options.checkpoint.clear();  // The reduced search's files, not this one's.
  options.resume.clear();
  const auto full = explorer(m, c.properties(), options);
  e.audit_detail =
      fmt::format("{}{}, {} states", checker::verdict_name(full.verdict),
                  full.property.empty() ? "" : " (" + full.property + ")", full.stats.states);
  if (full.stop == checker::Stop::InternalError) {
    e.audit_failed = true;
    err << "sortcheck: internal error in the unreduced search of --audit: " << full.detail << "\n";
  }
  const auto& reduced = e.result;
  if (full.verdict == checker::Verdict::Incomplete ||
      reduced.verdict == checker::Verdict::Incomplete)
    e.audit = Audit::Inconclusive;
  else
    e.audit = full.verdict == reduced.verdict ? Audit::Agrees : Audit::Disagrees;
  if (e.audit == Audit::Disagrees)
    err << fmt::format("sortcheck: --audit: the reduced search says {}, the unreduced {}\n",
                       checker::verdict_name(reduced.verdict), e.audit_detail);
}

}  // namespace

std::string Execution::search_name() const {
  if (result.race && result.race->found_by == checker::Finder::Dfs) return "race";
  return checker::order_name(options.order);
}

Execution execute(const model::ObjectSortingModel& m, const config::RunConfig& c,
                  const ExecuteOptions& how, std::ostream& err) {
  const auto origin = how.origin.value_or(checker::Clock::now());
  const Explorer explorer =
      how.explorer ? how.explorer
                   : Explorer([](const model::ObjectSortingModel& model,
                                 std::span<const properties::Property> properties,
                                 const checker::CheckOptions& options) {
                       return checker::explore(model, properties, options);
                     });
  Execution e;
  e.options = c.search;
  e.options.time_origin = origin;
  e.options.progress = how.progress;
  e.options.graph = how.graph;
  if (how.adjust) how.adjust(e.options);
  e.result = explorer(m, c.properties(), e.options);
  if (how.audit) audit(m, c, e.options, explorer, e, err);

  // The reported run, executed once with logs, within the same bounds.
  const auto& indices = e.indices();
  if (indices.empty() || (!how.finishing_run && !e.violated() && !e.failed_inside())) return e;
  checker::Bounds bounds(e.options, origin);
  const auto stop = [&] {
    e.run_bound = bounds.passed();
    return e.run_bound != checker::Bound::None;
  };
  std::string why;
  if (auto path = checker::replay_indices(m, indices, &why, stop))
    e.run = record(m, std::move(*path), stop);
  else if (e.run_bound == checker::Bound::None)
    throw std::logic_error("explored run does not replay: " + why);
  // Confirmed before anything reports it: the final state must violate the property (for
  // one judged at terminal states, it must also be terminal and unfinished).
  if (e.run && e.violated())
    for (const auto& p : c.selection.properties)
      if (p.name == e.result.property &&
          properties::fails_at(m, p, e.run->path.states.back()) == false)
        throw std::logic_error("replayed counterexample does not violate " + e.result.property);
  return e;
}

}  // namespace sortcheck::cli
