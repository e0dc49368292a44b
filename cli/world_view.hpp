#pragma once
/// The world picture that both the explorer (cli/explore.hpp) and the `--html` viewer
/// (cli/html_view.hpp) draw: the area and its subareas; each cell's objects, destinations and
/// agents side by side, one labelled row each; every agent coloured by its Fig. 1 state; the
/// waiting and the carrying groups boxed; who waits for whom as arrows (the §4 deadlock is a
/// cycle of them); each agent's inbox and the helps it holds; a legend; and Fig. 1 itself.
/// It is page text (CSS, script, HTML), drawn in the browser from the trace's JSON alone.

#include <string>
#include <string_view>

namespace sortcheck::cli {

/// The world picture's style sheet (no <style> element).
[[nodiscard]] std::string_view world_view_css();

/// A script (no <script> element) that defines `worldView` with:
///   draw(svg, scenario, state): draws `state` (state_json) of `scenario` (scenario_json);
///   legend(element): fills `element` with the picture's legend;
///   inboxes(state): the messages in flight, one line per recipient.
[[nodiscard]] std::string_view world_view_script();

/// Fig. 1, the reconstructed state diagram (docs/figures/figure1.svg, which a test keeps
/// equal to the model's transitions), as a collapsed <details> element.
[[nodiscard]] std::string figure1_details();

}  // namespace sortcheck::cli
