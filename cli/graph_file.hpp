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

/// Writes `graph` as DOT: one node per state labelled with every agent's phase, cell and
/// object, every object's status, the messages in flight and the queued helps; one arc per
/// transition labelled with its actions; initial states boxed, finished states doubled,
/// `counterexample`'s states and arcs (if any) red.
void write_dot(const model::ObjectSortingModel& m, const checker::Graph& graph,
               const checker::Path<model::ObjectSortingModel>* counterexample, std::ostream& out);

/// For a space too large to draw: `path` (red) and every state one action away from it
/// (grey), with the same labels.
void write_path_dot(const model::ObjectSortingModel& m,
                    const checker::Path<model::ObjectSortingModel>& path, std::ostream& out);

}  // namespace sortcheck::cli
