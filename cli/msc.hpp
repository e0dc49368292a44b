#pragma once
/// A message-sequence chart of a run as SVG (cf. SPIN's MSC): one lifeline per agent, one
/// arrow per message from the step that sent it to the step that delivered it (dashed to
/// the bottom if still in flight), each state an agent enters written on its lifeline, and
/// a deadlock's waiting agents marked at the end.

#include <string>
#include <string_view>

#include "cli/trace.hpp"

namespace sortcheck::cli {

/// `text` with `&`, `<`, `>` and `"` escaped, for SVG and HTML.
[[nodiscard]] std::string xml_escaped(std::string_view text);

/// The chart of `path`, a self-contained SVG document. Lifelines are `<line class="lifeline">`
/// and messages `<line class="message">`, so a reader (or a test) can count them.
[[nodiscard]] std::string msc_svg(const Model& m, const RecordedRun& run, const std::string& title);

}  // namespace sortcheck::cli
