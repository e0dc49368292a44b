#include "cli/world_view.hpp"

#include "cli/figure1_svg.hpp"

namespace sortcheck::cli {

namespace {

// Fig. 1's states by colour: the I- twin of a state (its subarea done) shares its colour.
constexpr const char* css = R"CSS(
svg.world text { font-size: 12px; font-family: sans-serif; }
.cell { fill: #fafafa; stroke: #ddd; }
.subarea { fill: none; stroke: #777; stroke-width: 2.5; }
.subarea-label, .cell-label { fill: #999; font-size: 10px !important; }
.object { fill: #e0b030; stroke: #a07000; } .object.delivered { fill: #bbb; stroke: #888; }
.object.unfound { fill: #f4e4b0; }
.dest { fill: none; stroke: #a07000; stroke-dasharray: 3 2; }
.route { fill: none; stroke: #a07000; stroke-dasharray: 5 4; opacity: 0.5; stroke-width: 1.5; }
.agent { stroke: white; stroke-width: 1; }
.agent.searching { fill: #4a7bd0; } .agent.reply { fill: #2a9d8f; }
.agent.helping { fill: #8e5ac8; } .agent.waiting { fill: #d04a4a; }
.agent.moving { fill: #3a9a3a; } .agent.returning { fill: #7a8aa0; } .agent.done { fill: #aaa; }
.group { fill: none; stroke-width: 1.5; rx: 4px; }
.group.waiting { stroke: #d04a4a; stroke-dasharray: 4 2; } .group.carried { stroke: #3a9a3a; }
.group-label { fill: #666; font-size: 10px !important; }
.agent-note { fill: #555; font-size: 10px !important; }
.wait-for { fill: none; stroke: #c00; stroke-width: 1.8; }
.legend { font-size: 12px; line-height: 20px; max-width: 720px; }
.legend svg { vertical-align: middle; margin-right: 2px; }
.legend span { white-space: nowrap; margin-right: 12px; }
)CSS";

constexpr const char* script = R"JS(
const worldView = (() => {
  "use strict";
  const ns = "http://www.w3.org/2000/svg";
  function add(parent, tag, attrs, text) {
    const e = document.createElementNS(ns, tag);
    for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
    if (text !== undefined) e.textContent = text;
    parent.appendChild(e);
    return e;
  }
  // The colour class of a Fig. 1 state (Lin & Hsu §3): its I- twin shares it.
  function phaseClass(phase) {
    const p = phase.replace(/^I-/, "");
    if (p === "SEARCHING") return "searching";
    if (p.endsWith("REPLY")) return "reply";
    if (p === "HELPING") return "helping";
    if (p === "WAITING") return "waiting";
    if (p === "MOVING") return "moving";
    if (p === "RETURNING") return "returning";
    return "done";
  }
  const key = (c) => c[0] + "," + c[1];
  const message = (m) => m.text + " from " + m.from;
  function agentRow(a, state, indent) {
    const inbox = state.in_flight.filter((m) => m.to === a.id).length;
    const held = state.queued.filter((q) => q.agent === a.id).map((q) => "help(" + q.help + ")");
    const note = [inbox ? "inbox " + inbox : "", held.length ? "holds " + held.join(", ") : ""]
        .filter((t) => t).join("; ");
    return {kind: "agent", a: a, indent: indent, note: note,
            text: a.id + " " + a.phase + (a.object ? " " + a.object : "")};
  }
  // What each cell shows, one row each: every object followed by its group (the agents
  // waiting at it or carrying it, boxed), the other agents, then the destinations.
  function layout(scenario, state) {
    const cells = new Map(), groups = [], placed = new Set();
    const put = (c, row) => {
      if (!cells.has(key(c))) cells.set(key(c), []);
      cells.get(key(c)).push(row);
      return cells.get(key(c)).length - 1;
    };
    state.objects.forEach((o) => {
      const first = put(o.cell, {kind: "object", o: o, indent: 0,
                                 text: o.id + " n=" + o.needs + (o.status === "unfound" ? "" : " " + o.status)});
      if (o.status !== "waiting" && o.status !== "carried") return;
      const phase = o.status === "carried" ? "moving" : "waiting";
      const members = state.agents.filter((a) => a.object === o.id && key(a.cell) === key(o.cell) &&
                                                 phaseClass(a.phase) === phase);
      let last = first;
      members.forEach((a) => { last = put(o.cell, agentRow(a, state, 10)); placed.add(a.id); });
      if (members.length)
        groups.push({cell: key(o.cell), first: first, last: last, kind: o.status,
                     text: o.status === "carried" ? "carried by " + members.length
                                                  : members.length + " of " + o.needs});
    });
    state.agents.forEach((a) => { if (!placed.has(a.id)) put(a.cell, agentRow(a, state, 0)); });
    state.objects.forEach((o, i) => {
      if (o.status !== "delivered")
        put(scenario.objects[i].to, {kind: "dest", id: o.id, indent: 0, text: "dest. of " + o.id});
    });
    return {cells: cells, groups: groups};
  }
  function textWidth(svg, text, cls) {
    const t = add(svg, "text", {class: cls, x: 0, y: -100}, text);
    const w = t.getComputedTextLength();
    svg.removeChild(t);
    return w;
  }
  // A wait-for arrow from agent row p to agent row q ({icon, end}: the icon's centre and
  // where the row's text ends). Between columns it runs from the right end of the left row
  // to the left of the right one's icon, a little above the rows' middle going right and
  // below going left, so that a->b and b->a part; in one column it loops out to the left.
  function waitPath(p, q) {
    const [px, py] = p.icon, [qx, qy] = q.icon;
    if (Math.abs(px - qx) < 40) {
      const out = Math.min(px, qx) - 22 - Math.min(30, Math.abs(py - qy) / 6);
      return "M" + (px - 7) + "," + py + " C" + out + "," + py + " " + out + "," + qy + " " +
          (qx - 9) + "," + (qy + (qy > py ? -2 : 2));
    }
    const right = qx > px;
    const [sx, sy] = right ? [p.end + 2, py - 3] : [px - 8, py + 3];
    const [ex, ey] = right ? [qx - 9, qy - 3] : [q.end + 8, qy + 3];
    const mid = (sx + ex) / 2;
    return "M" + sx + "," + sy + " C" + mid + "," + sy + " " + mid + "," + ey + " " + ex + "," + ey;
  }
  function draw(svg, scenario, state) {
    svg.textContent = "";
    svg.setAttribute("class", "world");
    const defs = add(svg, "defs", {});
    const marker = add(defs, "marker", {id: "wait-head", markerWidth: 8, markerHeight: 8, refX: 6,
                                        refY: 4, orient: "auto", markerUnits: "userSpaceOnUse"});
    add(marker, "path", {d: "M0,0 L8,4 L0,8 z", fill: "#c00"});
    const {cells, groups} = layout(scenario, state);
    const rh = 18;
    let most = 2, widest = 110;
    cells.forEach((rows) => {
      most = Math.max(most, rows.length);
      rows.forEach((r) => {
        const w = r.indent + 24 + textWidth(svg, r.text, r.kind + "-label") +
            (r.note ? 6 + textWidth(svg, r.note, "agent-note") : 0);
        widest = Math.max(widest, w);
      });
    });
    const cw = Math.ceil(widest + 34), ch = most * rh + 18, pad = 1;
    svg.setAttribute("width", scenario.width * cw + 2);
    svg.setAttribute("height", scenario.height * ch + 2);
    const corner = (k) => { const [x, y] = k.split(",").map(Number); return [x * cw + pad + 14, y * ch + pad]; };
    for (let y = 0; y < scenario.height; ++y)
      for (let x = 0; x < scenario.width; ++x) {
        add(svg, "rect", {class: "cell", x: x * cw + pad, y: y * ch + pad, width: cw, height: ch});
        add(svg, "text", {class: "cell-label", x: (x + 1) * cw - 3, y: (y + 1) * ch - 3,
                          "text-anchor": "end"}, "(" + x + "," + y + ")");
      }
    scenario.subareas.forEach((r, i) => {
      add(svg, "rect", {class: "subarea", x: r[0] * cw + pad, y: r[1] * ch + pad,
                        width: (r[2] - r[0] + 1) * cw, height: (r[3] - r[1] + 1) * ch});
      add(svg, "text", {class: "subarea-label", x: r[0] * cw + 4, y: (r[3] + 1) * ch - 3},
          "r" + (i + 1) + "'s subarea");
    });
    // Each row's icon centre.
    const icon = new Map(), agentRow = new Map(), objectIcon = new Map(), destIcon = new Map();
    cells.forEach((rows, k) => {
      const [x0, y0] = corner(k);
      rows.forEach((r, i) => {
        const c = [x0 + r.indent + 8, y0 + 14 + i * rh];
        icon.set(r, c);
        if (r.kind === "object") objectIcon.set(r.o.id, c);
        else if (r.kind === "dest") destIcon.set(r.id, c);
      });
    });
    destIcon.forEach((d, id) => {
      const o = objectIcon.get(id);
      add(svg, "line", {class: "route", x1: o[0], y1: o[1], x2: d[0], y2: d[1]});
    });
    groups.forEach((g) => {
      const [x0, y0] = corner(g.cell);
      add(svg, "rect", {class: "group " + g.kind, x: x0 - 2, y: y0 + 5 + g.first * rh,
                        width: cw - 16, height: (g.last - g.first + 1) * rh});
      add(svg, "text", {class: "group-label", x: x0 + cw - 22, y: y0 + 17 + g.first * rh,
                        "text-anchor": "end"}, g.text);
    });
    cells.forEach((rows) => rows.forEach((r) => {
      const [cx, cy] = icon.get(r);
      if (r.kind === "object")
        add(svg, "rect", {class: "object " + r.o.status, x: cx - 6, y: cy - 6, width: 12, height: 12});
      else if (r.kind === "dest")
        add(svg, "rect", {class: "dest", x: cx - 6, y: cy - 6, width: 12, height: 12});
      else
        add(svg, "circle", {class: "agent " + phaseClass(r.a.phase), cx: cx, cy: cy, r: 6.5});
      const label = add(svg, "text", {class: r.kind + "-label", x: cx + 10, y: cy + 4}, r.text);
      let end = cx + 10 + label.getComputedTextLength();
      if (r.note)
        end = add(svg, "text", {class: "agent-note", x: end + 6, y: cy + 4}, r.note)
                  .getComputedTextLength() + end + 6;
      if (r.kind === "agent") agentRow.set(r.a.id, {icon: [cx, cy], end: end});
    }));
    (state.wait_for || []).forEach((w) => {
      const p = agentRow.get(w.agent), q = agentRow.get(w.on);
      if (!p || !q) return;
      const path = add(svg, "path", {class: "wait-for", d: waitPath(p, q), "marker-end": "url(#wait-head)",
                                     "data-from": w.agent, "data-to": w.on});
      add(path, "title", {}, w.agent + " waits for " + w.on + ": " + w.why);
    });
  }
  function sample(shape, cls) {
    const s = document.createElementNS(ns, "svg");
    s.setAttribute("width", 16);
    s.setAttribute("height", 14);
    if (shape === "circle") add(s, "circle", {class: cls, cx: 8, cy: 7, r: 6});
    else if (shape === "rect") add(s, "rect", {class: cls, x: 2, y: 1, width: 12, height: 12});
    else if (shape === "line") add(s, "line", {class: cls, x1: 0, y1: 7, x2: 16, y2: 7});
    else {
      add(s, "path", {d: "M0,7 L10,7", class: "wait-for"});
      add(s, "path", {d: "M9,3 L16,7 L9,11 z", fill: "#c00"});
    }
    return s;
  }
  function legend(element) {
    element.textContent = "";
    element.className = "legend";
    const item = (shape, cls, text) => {
      const span = document.createElement("span");
      span.append(sample(shape, cls), text);
      element.append(span, " ");
    };
    const states = [["searching", "SEARCHING"], ["reply", "S-, R-, I-REPLY"], ["helping", "HELPING"],
                    ["waiting", "WAITING"], ["moving", "MOVING"], ["returning", "RETURNING"],
                    ["done", "SUB-FINISH, IDLE, FINISH"]];
    states.forEach(([cls, text]) => item("circle", "agent " + cls, text));
    element.append(document.createElement("br"));
    [["rect", "object", "object (n: agents it needs)"], ["rect", "dest", "its destination"],
     ["line", "route", "its way there"], ["rect", "group waiting", "group waiting (k of n)"],
     ["rect", "group carried", "group carrying"], ["arrow", "", "waits for"]]
        .forEach(([shape, cls, text]) => item(shape, cls, text));
    element.append(document.createElement("br"),
        "An agent's state is named as in Fig. 1; the I- twin of a state (its subarea done) " +
        "has its colour. Thick lines: the subareas. \u201cinbox k\u201d: k messages in flight " +
        "to it; \u201cholds help(o)\u201d: a help it received and has not answered.");
  }
  function inboxes(state) {
    const to = new Map();
    state.in_flight.forEach((m) => { if (!to.has(m.to)) to.set(m.to, []); to.get(m.to).push(message(m)); });
    return [...to.entries()].sort().map(([a, ms]) => "to " + a + ": " + ms.join(", ")).join("\n");
  }
  return {draw: draw, legend: legend, inboxes: inboxes};
})();
)JS";

}  // namespace

std::string_view world_view_css() { return css; }

std::string_view world_view_script() { return script; }

std::string figure1_details() {
  const std::string_view svg = figure1_svg();
  return "<details id=\"figure1\"><summary>Fig. 1: the agents' state diagram, drawn from the "
         "model's transitions</summary>" +
         std::string(svg.substr(svg.find("<svg"))) + "</details>";
}

}  // namespace sortcheck::cli
