#include "cli/msc.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

#include "model/format.hpp"
#include "model/names.hpp"
#include "properties/deadlock.hpp"

namespace sortcheck::cli {

std::string xml_escaped(std::string_view text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

constexpr int column = 150;  // Between lifelines.
constexpr int row = 34;      // Per step.
constexpr int left = 90, top = 70;

[[nodiscard]] int x_of(int agent) { return left + column * agent; }
[[nodiscard]] int y_of(std::size_t step) { return top + row * static_cast<int>(step); }

/// One message: sent in step `sent` (1-based), delivered in step `delivered` (0: never).
struct Arrow {
  model::Envelope e;
  std::size_t sent = 0, delivered = 0;
};

}  // namespace

std::string msc_svg(const Model& m, const RecordedRun& run, const std::string& title) {
  const Path& path = run.path;
  const int agents = m.world().agent_count();
  const std::size_t steps = path.actions.size();
  // Replay with logs: who sent what in which step, and who received what.
  std::vector<Arrow> arrows;
  std::map<std::pair<model::AgentId, model::AgentId>, std::vector<std::size_t>> pending;
  std::vector<std::vector<std::pair<int, std::string>>> entered(steps + 1);  // (agent, phase)
  for (std::size_t i = 0; i < steps; ++i) {
    const model::StepLog& log = run.logs[i];
    // Deliveries first: a message is received after it was sent, never in the same step.
    for (std::size_t a = 0; a < log.agents.size(); ++a)
      for (const auto& e : log.agents[a].received) {
        auto& queue = pending[{e.from, e.to}];  // Per-pair FIFO: the oldest open send.
        if (queue.empty()) continue;
        arrows[queue.front()].delivered = i + 1;
        queue.erase(queue.begin());
      }
    for (std::size_t a = 0; a < log.agents.size(); ++a) {
      for (const auto& e : log.agents[a].sent) {
        pending[{e.from, e.to}].push_back(arrows.size());
        arrows.push_back({e, i + 1, 0});
      }
      if (!log.agents[a].phases.empty())
        entered[i + 1].emplace_back(static_cast<int>(a),
                                    std::string(model::paper_name(log.agents[a].phases.back())));
    }
  }
  const int width = x_of(agents - 1) + left + 20;
  const int bottom = y_of(steps + 1);
  const int height = bottom + 60;
  std::string svg = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" "
      "viewBox=\"0 0 {0} {1}\" font-family=\"sans-serif\" font-size=\"11\">\n"
      "<defs><marker id=\"head\" markerWidth=\"8\" markerHeight=\"8\" refX=\"7\" refY=\"4\" "
      "orient=\"auto\"><path d=\"M0,0 L8,4 L0,8 z\" fill=\"#333\"/></marker></defs>\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<text x=\"10\" y=\"18\" font-size=\"13\" font-weight=\"bold\">{2}</text>\n",
      width, height, xml_escaped(title));
  // A band per step, under everything, invisible here: the viewer (cli/html_view.hpp)
  // highlights the current step's and goes to the step of a band clicked.
  for (std::size_t i = 1; i <= steps; ++i)
    svg += fmt::format(
        "<rect class=\"step\" data-step=\"{}\" x=\"0\" y=\"{}\" width=\"{}\" height=\"{}\" "
        "fill=\"white\" fill-opacity=\"0\"/>\n",
        i, y_of(i) - 2 * row / 3, width, row);
  // Step numbers, and a faint rule per step.
  for (std::size_t i = 1; i <= steps; ++i)
    svg += fmt::format(
        "<text x=\"8\" y=\"{0}\" fill=\"#888\">{1} {2}</text>"
        "<line x1=\"40\" y1=\"{0}\" x2=\"{3}\" y2=\"{0}\" stroke=\"#eee\"/>\n",
        y_of(i), m.options().semantics == model::Semantics::Sync ? "t=" : "#", i, width - 10);
  for (int a = 0; a < agents; ++a) {
    const auto& start = path.states.front().agents[static_cast<std::size_t>(a)];
    svg += fmt::format(
        "<text x=\"{0}\" y=\"{1}\" text-anchor=\"middle\" font-weight=\"bold\">{2}</text>\n"
        "<text x=\"{0}\" y=\"{3}\" text-anchor=\"middle\" fill=\"#555\">{4}</text>\n"
        "<line class=\"lifeline\" x1=\"{0}\" y1=\"{5}\" x2=\"{0}\" y2=\"{6}\" stroke=\"#999\" "
        "stroke-width=\"2\"/>\n",
        x_of(a), top - 30, model::agent_name(static_cast<model::AgentId>(a)), top - 16,
        xml_escaped(std::string(model::paper_name(start.phase))), top - 8, bottom);
  }
  // A broadcast (one sender, one message, several receivers, delivered together: help,
  // sub-fin and blocked under sync) is one fan, labelled once: a bus from the sender just
  // above the step's row, and from it an arrow to each receiver. Fans sent in the same step
  // take lanes a little apart.
  std::map<std::tuple<model::AgentId, std::size_t, std::size_t, std::string>,
           std::vector<const Arrow*>>
      fans;
  for (const Arrow& arrow : arrows)
    fans[{arrow.e.from, arrow.sent, arrow.delivered, model::message_text(arrow.e)}].push_back(
        &arrow);
  std::map<std::size_t, int> lanes;  // Fans so far, per step.
  // A broadcast delivered at several steps (async) is labelled once, at its sender.
  std::set<std::tuple<model::AgentId, std::size_t, std::string>> labelled;
  const auto label_at = [&](int x, int y, bool rightwards, const std::string& text) {
    svg += fmt::format(
        "<text x=\"{}\" y=\"{}\" text-anchor=\"{}\" fill=\"#036\" stroke=\"white\" "
        "stroke-width=\"3\" paint-order=\"stroke\">{}</text>\n",
        x + (rightwards ? 8 : -8), y - 3, rightwards ? "start" : "end", xml_escaped(text));
  };
  for (const auto& [key, group] : fans) {
    const auto& [from, sent, delivered, label] = key;
    const int x1 = x_of(from);
    const int y1 = y_of(sent) - row / 3;
    const int y2 = delivered != 0 ? y_of(delivered) - row / 3 : bottom;
    const std::string dash = delivered != 0 ? "" : " stroke-dasharray=\"4 3\"";
    const std::string in_flight = delivered != 0 ? "" : " (still in flight)";
    if (group.size() == 1) {
      const int x2 = x_of(group.front()->e.to);
      svg += fmt::format(
          "<g><title>{} -&gt; {}: {}{}</title><line class=\"message\" x1=\"{}\" y1=\"{}\" "
          "x2=\"{}\" y2=\"{}\" stroke=\"#333\" marker-end=\"url(#head)\"{}/></g>\n",
          model::agent_name(from), model::agent_name(group.front()->e.to), xml_escaped(label),
          in_flight, x1, y1, x2, y2, dash);
      // Near the sender, on the side the message goes.
      if (labelled.insert({from, sent, label}).second) label_at(x1, y1, x2 > x1, label);
      continue;
    }
    const int yb = y_of(sent) - 13 - 5 * (lanes[sent]++ % 3);
    std::vector<std::string> to;
    int lo = x1, hi = x1;
    for (const Arrow* a : group) {
      const int x = x_of(a->e.to);
      to.push_back(model::agent_name(a->e.to));
      lo = std::min(lo, x + (x < x1 ? 14 : -14));
      hi = std::max(hi, x + (x < x1 ? 14 : -14));
    }
    const std::string receivers = static_cast<int>(group.size()) == agents - 1
                                      ? "all"
                                      : fmt::format("{}", fmt::join(to, ", "));
    svg += fmt::format(
        "<g class=\"fan\"><title>{} -&gt; {}: {}{}</title><circle cx=\"{}\" cy=\"{}\" r=\"2.5\" "
        "fill=\"#333\"/><line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#333\"{}/>\n",
        model::agent_name(from), receivers, xml_escaped(label), in_flight, x1, yb, lo, yb, hi, yb,
        dash);
    for (const Arrow* a : group) {
      const int x = x_of(a->e.to);
      svg += fmt::format(
          "<line class=\"message\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#333\" "
          "marker-end=\"url(#head)\"{}/>\n",
          x + (x < x1 ? 14 : -14), yb, x, y2, dash);
    }
    svg += "</g>\n";
    label_at(x1, yb, hi > x1, label + " to " + receivers);
  }
  for (std::size_t i = 1; i <= steps; ++i)
    for (const auto& [a, phase] : entered[i])
      svg += fmt::format(
          "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"14\" rx=\"3\" fill=\"#ffd\" "
          "stroke=\"#cc9\"/><text class=\"state\" x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}"
          "</text>\n",
          x_of(a) - 38, y_of(i) - 10, 76, x_of(a), y_of(i) + 1, xml_escaped(phase));
  // The end: a deadlock's waiting agents, each with the object it waits at.
  const auto& last = path.states.back();
  if (properties::is_paper_deadlock(last)) {
    svg += fmt::format(
        "<text x=\"10\" y=\"{}\" fill=\"#b00\" font-weight=\"bold\">deadlock: "
        "every agent waits, nothing in flight</text>\n",
        bottom + 40);
    for (int a = 0; a < agents; ++a)
      svg += fmt::format(
          "<rect class=\"waiting\" x=\"{}\" y=\"{}\" width=\"80\" height=\"18\" fill=\"none\" "
          "stroke=\"#b00\" stroke-width=\"2\"/><text x=\"{}\" y=\"{}\" text-anchor=\"middle\" "
          "fill=\"#b00\">waits at {}</text>\n",
          x_of(a) - 40, bottom + 4, x_of(a), bottom + 17,
          model::object_name(last.agents[static_cast<std::size_t>(a)].object));
  }
  return svg + "</svg>\n";
}

}  // namespace sortcheck::cli
