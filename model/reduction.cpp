/// Partial-order reduction for async semantics: stubborn sets (docs/reduction.md).

#include "model/object_sorting_model.hpp"

namespace sortcheck::model {

bool ObjectSortingModel::reduction_applies(std::uint32_t reads) const {
  return options_.semantics == Semantics::Async && (reads & ~reduction_safe_reads) == 0;
}

bool ObjectSortingModel::stubborn_set(const State&, std::uint32_t, std::vector<Action>&) const {
  return false;
}

bool ObjectSortingModel::for_each_reduced_successor(const State& s, std::uint32_t reads,
                                                    SuccessorVisitor visit) const {
  std::vector<Action> chosen;
  if (!reduction_applies(reads) || !stubborn_set(s, reads, chosen)) return false;
  for (const Action& a : chosen) expand(s, a, visit);
  return true;
}

void ObjectSortingModel::reduced_actions(const State& s, std::uint32_t reads,
                                         std::vector<Action>& out) const {
  for_each_reduced_successor(s, reads, [&](const Action& a, const State&) { out.push_back(a); });
}

}  // namespace sortcheck::model
