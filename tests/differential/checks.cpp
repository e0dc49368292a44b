#include "tests/differential/checks.hpp"

#include <cstdlib>

#include "checker/path.hpp"
#include "properties/catalogue.hpp"

namespace sortcheck::differential {

std::uint64_t env_number(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::strtoull(v, nullptr, 10) : fallback;
}

bool complete(const checker::CheckResult& r) {
  if (r.verdict == checker::Verdict::Holds) return true;
  const auto* p = r.verdict == checker::Verdict::Violated ? properties::find(r.property) : nullptr;
  return p != nullptr && p->expectation == checker::Expectation::Terminates;
}

std::string counterexample_error(const model::ObjectSortingModel& m,
                                 const checker::CheckResult& r) {
  const auto* p = properties::find(r.property);
  if (p == nullptr) return "no property " + r.property;
  std::string why;
  const auto path = checker::replay_indices(m, r.path, &why);
  if (!path) return "does not replay: " + why;
  if (const auto fails = properties::fails_at(m, *p, path->states.back())) {
    return *fails ? "" : "its last state does not fail " + r.property;
  }
  // Termination: a lasso's cycle closes; a run to a state with no way to a valid end is
  // only replayed.
  if (r.cycle_start) {
    if (*r.cycle_start >= path->actions.size()) return "a cycle without a step";
    if (!(path->states[*r.cycle_start] == path->states.back())) return "its cycle does not close";
  }
  return "";
}

}  // namespace sortcheck::differential
