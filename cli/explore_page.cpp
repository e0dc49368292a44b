// The explorer's page (cli/explore.hpp): HTML, CSS and script in one, fetched from the
// explorer itself and from nowhere else. The script asks /api/state for the state at the
// URL's path (`#path=0/0/1`, or `?path=`), draws it, lists the enabled actions; a click
// extends the path (history.pushState, so back and forward walk the path).

#include "cli/explore.hpp"
#include "cli/world_view.hpp"

namespace sortcheck::cli {

namespace {

constexpr const char* head = R"HTML(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>sortcheck explore</title>
<link rel="icon" href="data:,">
<style>
body { font-family: sans-serif; margin: 12px 16px; color: #222; }
h1 { font-size: 18px; margin: 0 0 4px; } h2 { font-size: 15px; margin: 14px 0 4px; }
#config { color: #555; font-size: 13px; }
#main { display: flex; gap: 24px; align-items: flex-start; margin-top: 10px; }
#left { flex: none; } #right { flex: 1; min-width: 360px; }
#bar { margin: 6px 0; } #bar code { background: #eef; padding: 1px 4px; }
#error { color: #b00; font-weight: bold; white-space: pre-wrap; }
#check-status { white-space: pre-wrap; font-size: 13px; margin-top: 4px; }
pre { margin: 2px 0 6px; font-size: 12px; white-space: pre-wrap; }
table { border-collapse: collapse; font-size: 13px; }
td, th { border: 1px solid #ccc; padding: 2px 6px; text-align: left; }
.fails { color: #b00; font-weight: bold; } .holds { color: #070; }
#actions { padding-left: 0; list-style: none; }
#actions li { margin: 4px 0; border-left: 3px solid #ccd; padding-left: 6px; }
#actions button { font-family: monospace; font-size: 13px; cursor: pointer; }
.unchanged { color: #888; font-size: 12px; }
#legend { margin-top: 6px; }
details svg { max-width: 100%; height: auto; }
)HTML";

// Between the two: the world picture's style sheet (cli/world_view.hpp).
constexpr const char* body = R"HTML(</style></head><body>
<h1 id="title">sortcheck explore</h1>
<div id="config"></div>
<div id="bar">state <code id="path"></code> (<span id="depth"></span> steps from the initial
state; share the address to share the state)
<button id="initial">initial state</button> <button id="up">back one step</button>
<button id="check">check from here</button></div>
<div id="check-status"></div>
<div id="error"></div>
<div id="main">
<div id="left"><svg id="grid" xmlns="http://www.w3.org/2000/svg"></svg>
<div id="legend"></div>
<h2>Messages in flight</h2><pre id="in-flight"></pre>
<h2>Queued helps</h2><pre id="queued"></pre>
<h2>State</h2><pre id="state-text"></pre>
</div>
<div id="right">
<h2>Properties here</h2><table id="verdicts"></table>
<div id="last"></div>
<h2>Enabled actions</h2><ol id="actions"></ol>
</div></div>
)HTML";

// Then Fig. 1 and the world picture's script (cli/world_view.hpp), and then the page's own.
constexpr const char* script = R"HTML(
"use strict";
let scenario = null, current = null;
const $ = (id) => document.getElementById(id);
window.onerror = (msg) => { $("error").textContent = "script error: " + msg; };
async function getJSON(url, options) {
  const r = await fetch(url, options);
  const j = await r.json();
  if (!r.ok) throw new Error(j.error || r.statusText);
  return j;
}
function urlPath() {
  const h = new URLSearchParams(location.hash.slice(1));
  if (h.has("path")) return h.get("path");
  const q = new URLSearchParams(location.search);
  if (q.has("path")) return q.get("path");
  return null;
}
async function show(path, push) {
  try {
    const s = await getJSON("/api/state?path=" + encodeURIComponent(path));
    current = s;
    $("error").textContent = "";
    render(s);
    const url = location.pathname + "#path=" + s.path;
    if (push) history.pushState({path: s.path}, "", url);
    else history.replaceState({path: s.path}, "", url);
    document.body.dataset.path = s.path;
  } catch (e) {
    $("error").textContent = e.message;
    document.body.dataset.error = e.message;
  }
}
function message(m) { return m.text + " " + m.from + "->" + m.to; }
function render(s) {
  $("path").textContent = s.path;
  $("depth").textContent = s.depth;
  worldView.draw($("grid"), scenario, s.world);
  $("in-flight").textContent = s.world.in_flight.length ? s.world.in_flight.map(message).join("\n") : "none";
  $("queued").textContent = s.world.queued.length ?
      s.world.queued.map((q) => q.agent + " holds help(" + q.help + ")").join("\n") : "none";
  $("state-text").textContent = s.text + (s.finished ? "task finished\n" : "") +
      (s.deadlock ? "the paper's deadlock configuration: every agent waiting, nothing in flight\n" : "") +
      (s.wait_for ? "wait-for:\n" + s.wait_for : "") + (s.persistence || "");
  const table = $("verdicts");
  table.textContent = "";
  const head = table.insertRow();
  ["property", "group", "here"].forEach((h) => { const th = document.createElement("th"); th.textContent = h; head.appendChild(th); });
  s.properties.forEach((p) => {
    const row = table.insertRow();
    row.insertCell().textContent = p.name;
    row.insertCell().textContent = p.group;
    const v = row.insertCell();
    v.textContent = p.verdict;
    v.className = p.verdict === "fails" ? "fails" : p.verdict === "holds" ? "holds" : "";
    row.dataset.property = p.name;
    row.dataset.verdict = p.verdict;
  });
  $("last").innerHTML = "";
  if (s.last) {
    const h = document.createElement("h2");
    h.textContent = "The step that led here: " + s.last.text;
    const pre = document.createElement("pre");
    pre.textContent = s.last.step;
    $("last").append(h, pre);
  }
  const list = $("actions");
  list.textContent = "";
  if (!s.actions.length) list.textContent = "none: no action is enabled";
  s.actions.forEach((a) => {
    const li = document.createElement("li");
    const b = document.createElement("button");
    b.className = "action";
    b.dataset.index = a.index;
    b.textContent = a.index + ": " + a.text;
    b.onclick = () => show(s.path + "/" + a.index, true);
    li.appendChild(b);
    if (a.unchanged) {
      const u = document.createElement("span");
      u.className = "unchanged";
      u.textContent = "  (changes nothing: time passes)";
      li.appendChild(u);
    }
    const pre = document.createElement("pre");
    pre.textContent = a.step;
    li.appendChild(pre);
    list.appendChild(li);
  });
}
async function check() {
  const from = current.path;
  $("check").disabled = true;
  $("check-status").textContent = "checking " + scenario.properties.join(",") +
      " by breadth-first search from this state, " + from + " (at most " + scenario.check_seconds + " s)...";
  try {
    const r = await getJSON("/api/check?path=" + encodeURIComponent(from), {method: "POST"});
    let text = "check from " + r.from + " (" + r.checked.join(",") + ", time limit " + r.time_limit +
        " s): " + r.result + ", " + r.states + " states, " + r.seconds.toFixed(2) + " s";
    if (r.result === "holds") text += "\nholds on " + r.scope;
    if (r.bound) text += ", stopped by " + r.bound + ": nothing is claimed beyond the states searched";
    if (r.detail) text += "\n" + r.detail;
    if (r.result === "violated") {
      text += "\ncounterexample to " + r.property + ", " + r.steps_from_here + " steps from here (" +
          r.steps + " from the initial state), a shortest from here: shown";
      await show(r.path, true);
    }
    $("check-status").textContent = text;
    document.body.dataset.check = r.result;
  } catch (e) {
    $("check-status").textContent = "check failed: " + e.message;
  }
  $("check").disabled = false;
}
async function start() {
  scenario = await getJSON("/api/scenario");
  $("title").textContent = "sortcheck explore: " + scenario.name;
  document.title = "sortcheck explore: " + scenario.name;
  $("config").textContent = scenario.file + ": strategy " + scenario.strategy + ", semantics " +
      scenario.semantics + (scenario.semantics === "sync" && scenario.latency > 1 ? ", latency " + scenario.latency : "") +
      ", readings " + scenario.readings + ", properties " + scenario.properties.join(",") +
      "; \"check from here\" searches the states reachable from the state shown, for at most " +
      scenario.check_seconds + " s";
  $("initial").onclick = () => show("0", true);
  $("up").onclick = () => {
    const parts = current.path.split("/");
    if (parts.length > 1) show(parts.slice(0, -1).join("/"), true);
  };
  $("check").onclick = check;
  const onUrl = () => {
    const p = urlPath() || scenario.start;
    if (!current || p !== current.path) show(p, false);
  };
  window.addEventListener("popstate", onUrl);
  window.addEventListener("hashchange", onUrl);
  await show(urlPath() || scenario.start, false);
}
worldView.legend($("legend"));
start().catch((e) => { $("error").textContent = e.message; });
)HTML";

}  // namespace

const std::string& explore_page() {
  static const std::string page =
      std::string(head) + std::string(world_view_css()) + body + figure1_details() + "<script>" +
      std::string(world_view_script()) + "</script><script>" + script + "</script></body></html>\n";
  return page;
}

}  // namespace sortcheck::cli
