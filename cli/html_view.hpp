#pragma once
/// A trace viewer in one self-contained HTML file: a step slider (keys, and an address per
/// step, `#step=k`) over the world picture of cli/world_view.hpp and what happened in each
/// step; Fig. 1; and the message-sequence chart, whose rows are linked to the slider. No
/// network, no library.

#include <string>

#include "cli/trace.hpp"

namespace sortcheck::cli {

/// `trace` is the run's JSON trace (json_trace, full detail); `msc` its chart (msc_svg).
[[nodiscard]] std::string html_view(const Model& m, const nlohmann::json& trace,
                                    const std::string& msc, const std::string& title);

}  // namespace sortcheck::cli
