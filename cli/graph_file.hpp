#pragma once
/// `check --graph FILE.dot`: the explored state graph in Graphviz form, for small spaces.

#include <cstddef>
#include <iosfwd>

#include "checker/options.hpp"
#include "checker/path.hpp"
#include "model/object_sorting_model.hpp"

namespace sortcheck::cli {

/// Spaces larger than this are not drawn (a note says so): nobody reads a bigger picture.
inline constexpr std::size_t max_graph_states = 5000;

/// Writes `graph` as DOT: one node per state labelled with the agents' phases and the
/// objects' status, initial states boxed, finished states doubled, the states of
/// `counterexample` (if any) red.
void write_dot(const model::ObjectSortingModel& m, const checker::Graph& graph,
               const checker::Path<model::ObjectSortingModel>* counterexample, std::ostream& out);

}  // namespace sortcheck::cli
