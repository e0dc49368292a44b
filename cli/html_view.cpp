#include "cli/html_view.hpp"

#include <fmt/format.h>

#include "cli/msc.hpp"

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

// The viewer's page. The script draws step `k` from the trace's data alone; on load it draws
// every step once (so a broken step shows at once), then the first, and says so in #status.
constexpr const char* page = R"HTML(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>
body {{ font-family: sans-serif; margin: 16px; color: #222; }}
#controls {{ margin: 12px 0; }} #controls input {{ width: 420px; vertical-align: middle; }}
#view {{ display: flex; gap: 24px; align-items: flex-start; }}
#details {{ white-space: pre-wrap; font-family: monospace; font-size: 12px; max-width: 640px; }}
.cell {{ fill: #fafafa; stroke: #ddd; }} .subarea {{ fill: none; stroke: #888; stroke-width: 2; }}
.agent {{ fill: #4a7bd0; }} .agent.waiting {{ fill: #d04a4a; }} .object {{ fill: #e0b030; }}
#msc {{ overflow-x: auto; border-top: 1px solid #ccc; margin-top: 16px; padding-top: 8px; }}
</style></head><body>
<h2>{title}</h2>
<div id="status">loading</div>
<div id="controls"><button id="prev">&lt;</button>
<input id="step" type="range" min="0" value="0"> <button id="next">&gt;</button>
<span id="label"></span></div>
<div id="view"><svg id="grid" xmlns="http://www.w3.org/2000/svg"></svg><div id="details"></div></div>
<div id="msc">{msc}</div>
<script id="trace" type="application/json">{trace}</script>
<script id="world" type="application/json">{world}</script>
<script>
"use strict";
window.onerror = (msg) => {{ document.getElementById("status").textContent = "script error: " + msg; }};
const trace = JSON.parse(document.getElementById("trace").textContent);
const world = JSON.parse(document.getElementById("world").textContent);
const states = [trace.initial].concat(trace.steps);
const size = Math.max(16, Math.min(60, Math.floor(480 / Math.max(world.width, world.height))));
const grid = document.getElementById("grid");
const ns = "http://www.w3.org/2000/svg";
grid.setAttribute("width", world.width * size + 2);
grid.setAttribute("height", world.height * size + 2);
function add(tag, attrs, text) {{
  const e = document.createElementNS(ns, tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text !== undefined) e.textContent = text;
  grid.appendChild(e);
  return e;
}}
function centre(c) {{ return [c[0] * size + size / 2 + 1, c[1] * size + size / 2 + 1]; }}
function message(m) {{ return m.text + " " + m.from + "->" + m.to; }}
function render(k) {{
  const s = states[k];
  grid.textContent = "";
  for (let y = 0; y < world.height; ++y)
    for (let x = 0; x < world.width; ++x)
      add("rect", {{class: "cell", x: x * size + 1, y: y * size + 1, width: size, height: size}});
  world.subareas.forEach((r, i) => {{
    add("rect", {{class: "subarea", x: r[0] * size + 1, y: r[1] * size + 1,
                 width: (r[2] - r[0] + 1) * size, height: (r[3] - r[1] + 1) * size}});
  }});
  s.objects.forEach((o) => {{
    if (o.status === "delivered") return;
    const [cx, cy] = centre(o.cell);
    add("rect", {{class: "object", x: cx - size / 3, y: cy - size / 3, width: 2 * size / 3,
                 height: 2 * size / 3}});
    add("text", {{x: cx, y: cy + 4, "text-anchor": "middle", "font-size": 11}}, o.id);
  }});
  s.agents.forEach((a, i) => {{
    const [cx, cy] = centre(a.cell);
    const dx = (i % 3 - 1) * size / 5;
    add("circle", {{class: "agent" + (a.phase.includes("WAITING") ? " waiting" : ""),
                   cx: cx + dx, cy: cy - size / 6, r: size / 5}});
    add("text", {{x: cx + dx, y: cy - size / 6 + 4, "text-anchor": "middle", "font-size": 10,
                 fill: "white"}}, a.id);
  }});
  const lines = [];
  if (k === 0) lines.push("initial state");
  else lines.push((trace.time === "time units" ? "t=" : "step ") + s.time + ": " + s.text +
                  "  (" + s.actor + ")");
  s.agents.forEach((a) => lines.push("  " + a.id + " " + a.phase + " at (" + a.cell + ")" +
                                     (a.object ? " with " + a.object : "")));
  if (k > 0) {{
    s.decisions.forEach((d) => lines.push("  " + d.agent + " " + d.module + ": " + d.note));
    if (s.received.length) lines.push("received: " + s.received.map(message).join(", "));
    if (s.sent.length) lines.push("sent: " + s.sent.map(message).join(", "));
  }}
  lines.push("in flight: " + (s.in_flight.length ? s.in_flight.map(message).join(", ") : "none"));
  if (s.queued.length) lines.push("queued helps: " + s.queued.map((q) => q.agent + " " + q.help).join(", "));
  document.getElementById("details").textContent = lines.join("\n");
  document.getElementById("label").textContent = "step " + k + " of " + (states.length - 1);
  document.getElementById("step").value = k;
}}
const slider = document.getElementById("step");
slider.max = states.length - 1;
slider.oninput = () => render(Number(slider.value));
document.getElementById("prev").onclick = () => render(Math.max(0, Number(slider.value) - 1));
document.getElementById("next").onclick = () => render(Math.min(states.length - 1, Number(slider.value) + 1));
for (let k = 0; k < states.length; ++k) render(k);
render(0);
document.getElementById("status").textContent = "rendered " + states.length + " states";
</script></body></html>
)HTML";

}  // namespace

std::string html_view(const Model& m, const nlohmann::json& trace, const std::string& msc,
                      const std::string& title) {
  const nlohmann::json world = scenario_json(m);
  // The chart without its XML declaration, inline.
  const std::string svg = msc.substr(msc.find("<svg"));
  return fmt::format(page, fmt::arg("title", xml_escaped(title)), fmt::arg("msc", svg),
                     fmt::arg("trace", script_safe(trace.dump())),
                     fmt::arg("world", script_safe(world.dump())));
}

}  // namespace sortcheck::cli
