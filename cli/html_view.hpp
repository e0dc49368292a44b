#pragma once
/// A trace viewer in one self-contained HTML file: the message-sequence chart of the run,
/// and a step slider that draws the area, the subareas, the agents, the objects and the
/// messages in flight at each step, with what happened in it. No network, no library.

#include <string>

#include "cli/trace.hpp"

namespace sortcheck::cli {

/// `trace` is the run's JSON trace (json_trace, full detail); `msc` its chart (msc_svg).
[[nodiscard]] std::string html_view(const Model& m, const nlohmann::json& trace,
                                    const std::string& msc, const std::string& title);

}  // namespace sortcheck::cli
