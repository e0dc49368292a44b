#include "cli/html_view.hpp"

#include <fmt/format.h>

#include "cli/msc.hpp"
#include "cli/world_view.hpp"

namespace sortcheck::cli {

namespace {

/// JSON inside <script>: "</" would end the element, so it is written "<\/".
[[nodiscard]] std::string script_safe(const std::string& json) {
  std::string out;
  for (std::size_t i = 0; i < json.size(); ++i) {
    out += json[i];
    if (json[i] == '<' && i + 1 < json.size() && json[i + 1] == '/') out += '\\';
  }
  return out;
}

// The viewer's page. The script draws step `k` from the trace's data alone (the world with
// cli/world_view.hpp's picture); on load it draws every step once, so that a broken step
// shows at once in #status, and then the step the address names (#step=k).
constexpr const char* page = R"HTML(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>
body {{ font-family: sans-serif; margin: 16px; color: #222; }}
h2 {{ font-size: 17px; margin: 0 0 6px; }}
#status {{ color: #b00; font-weight: bold; }}
#controls {{ margin: 10px 0; }} #controls input {{ width: 420px; vertical-align: middle; }}
#keys {{ color: #777; font-size: 12px; margin-left: 8px; }}
#view {{ display: flex; gap: 24px; align-items: flex-start; }}
#details {{ white-space: pre-wrap; font-family: monospace; font-size: 12px; min-width: 380px;
            max-width: 640px; }}
#msc {{ overflow: auto; max-height: 560px; border-top: 1px solid #ccc; margin-top: 16px;
        padding-top: 8px; }}
#msc rect.step {{ cursor: pointer; }} #msc rect.step.current {{ fill: #fff1b8; fill-opacity: 1; }}
details {{ margin-top: 12px; }} details svg {{ max-width: 100%; height: auto; }}
{world_css}
</style></head><body>
<h2>{title}</h2>
<div id="status"></div>
<div id="controls"><button id="prev" title="previous step (left arrow)">&lt;</button>
<input id="step" type="range" min="0" value="0" aria-label="step">
<button id="next" title="next step (right arrow)">&gt;</button>
<span id="label"></span> <a id="link" href="#step=0">link to this step</a>
<span id="keys">keys: &larr; &rarr; one step, PgUp PgDn ten, Home End the ends; a click
on the chart below goes to its step</span></div>
<div id="view"><div><svg id="grid" xmlns="http://www.w3.org/2000/svg"></svg>
<div id="legend"></div></div><div id="details"></div></div>
{figure1}
<div id="msc">{msc}</div>
<script id="trace" type="application/json">{trace}</script>
<script id="world" type="application/json">{world}</script>
<script>{world_script}</script>
<script>
"use strict";
const $ = (id) => document.getElementById(id);
window.onerror = (msg) => {{ $("status").textContent = "script error: " + msg; }};
const trace = JSON.parse($("trace").textContent);
const world = JSON.parse($("world").textContent);
const states = [trace.initial].concat(trace.steps);
const slider = $("step");
const bands = [...document.querySelectorAll("#msc rect.step")];
const message = (m) => m.text + " " + m.from + "->" + m.to;
let current = 0;
function details(k, s) {{
  const lines = [];
  if (k === 0) lines.push("initial state");
  else lines.push((trace.time === "time units" ? "t=" : "step ") + s.time + ": " + s.text +
                  "  (" + s.actor + ")");
  s.agents.forEach((a) => lines.push("  " + a.id + " " + a.phase + " at (" + a.cell + ")" +
                                     (a.object ? " with " + a.object : "")));
  if (k > 0) {{
    s.decisions.forEach((d) => lines.push("  " + d.agent + " " + d.note));
    if (s.received.length) lines.push("received: " + s.received.map(message).join(", "));
    if (s.sent.length) lines.push("sent: " + s.sent.map(message).join(", "));
  }}
  lines.push("in flight: " + (s.in_flight.length ? "\n" + worldView.inboxes(s) : "none"));
  if (s.queued.length) lines.push("queued helps: " + s.queued.map((q) => q.agent + " " + q.help).join(", "));
  if (s.wait_for && s.wait_for.length)
    lines.push("wait-for:\n" + s.wait_for.map((w) => "  " + w.agent + " waits for " + w.on + ": " + w.why).join("\n"));
  return lines.join("\n");
}}
// Scrolls the chart (not the page) so that the step's band shows.
function reveal(band) {{
  const box = $("msc"), r = band.getBoundingClientRect(), c = box.getBoundingClientRect();
  if (r.top < c.top) box.scrollTop -= c.top - r.top;
  else if (r.bottom > c.bottom) box.scrollTop += r.bottom - c.bottom;
}}
function render(k, scroll) {{
  current = k;
  const s = states[k];
  if (s.agents) worldView.draw($("grid"), world, s);
  $("details").textContent = s.agents ? details(k, s) : "step " + k + ": the trace leaves this state out";
  $("label").textContent = "step " + k + " of " + (states.length - 1);
  slider.value = k;
  $("link").href = "#step=" + k;
  bands.forEach((b) => b.classList.toggle("current", Number(b.dataset.step) === k));
  if (scroll && k > 0) reveal(bands[k - 1]);
  try {{ history.replaceState(null, "", "#step=" + k); }} catch (e) {{ /* a file: URL may refuse */ }}
}}
const go = (k) => render(Math.max(0, Math.min(states.length - 1, k)), true);
slider.max = states.length - 1;
slider.oninput = () => render(Number(slider.value), true);
$("prev").onclick = () => go(current - 1);
$("next").onclick = () => go(current + 1);
document.addEventListener("keydown", (e) => {{
  if (e.target === slider || e.altKey || e.ctrlKey || e.metaKey) return;
  const to = {{ArrowLeft: current - 1, ArrowRight: current + 1, PageUp: current - 10,
               PageDown: current + 10, Home: 0, End: states.length - 1}}[e.key];
  if (to === undefined) return;
  e.preventDefault();
  go(to);
}});
// A click on the chart goes to the step of the row it falls in.
$("msc").addEventListener("click", (e) => {{
  const band = bands.find((b) => {{
    const r = b.getBoundingClientRect();
    return e.clientY >= r.top && e.clientY < r.bottom;
  }});
  if (band) render(Number(band.dataset.step), false);
}});
const fromUrl = () => {{
  const k = Number(new URLSearchParams(location.hash.slice(1)).get("step"));
  return Number.isInteger(k) && k >= 0 && k < states.length ? k : 0;
}};
window.addEventListener("hashchange", () => {{ if (fromUrl() !== current) render(fromUrl(), true); }});
worldView.legend($("legend"));
const first = fromUrl();
for (let k = 0; k < states.length; ++k) render(k, false);
render(first, true);
document.body.dataset.rendered = states.length;
</script></body></html>
)HTML";

}  // namespace

std::string html_view(const Model& m, const nlohmann::json& trace, const std::string& msc,
                      const std::string& title) {
  const nlohmann::json world = scenario_json(m);
  // The chart without its XML declaration, inline.
  const std::string svg = msc.substr(msc.find("<svg"));
  return fmt::format(
      page, fmt::arg("title", xml_escaped(title)), fmt::arg("msc", svg),
      fmt::arg("trace", script_safe(trace.dump())), fmt::arg("world", script_safe(world.dump())),
      fmt::arg("world_css", world_view_css()), fmt::arg("world_script", world_view_script()),
      fmt::arg("figure1", figure1_details()));
}

}  // namespace sortcheck::cli
