#include "model/format.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace sortcheck::model {

std::string message_text(const Envelope& e) {
  switch (e.kind) {
    case MessageKind::Help:
    case MessageKind::Accept:
    case MessageKind::Reject:
    case MessageKind::Blocked:
      return fmt::format("{}({})", paper_name(e.kind), object_name(e.object));
    case MessageKind::WillHelp:
      return fmt::format("will-help({}, at {}{})", object_name(e.object), cell_name(e.pos),
                         e.waiting ? ", waiting" : "");
    case MessageKind::SubFin:
    case MessageKind::Busy:
    case MessageKind::IsBlocked:
    case MessageKind::NotBlocked: return std::string(paper_name(e.kind));
  }
  return "?";
}

std::string action_text(const ObjectSortingModel& m, const WorldState& s, const Action& a) {
  std::string text;
  switch (a.kind) {
    case ActionKind::Tick: text = "tick"; break;
    case ActionKind::Step: text = fmt::format("step {}", agent_name(a.agent)); break;
    case ActionKind::Carry: text = fmt::format("carry {}", object_name(a.agent)); break;
    case ActionKind::Deliver: {
      std::string what = "?";
      for (const Envelope& e : s.in_flight)
        if (e.to == a.agent && e.from == a.peer) {
          what = message_text(e);
          break;
        }
      text = fmt::format("deliver {} {}->{}", what, agent_name(a.peer), agent_name(a.agent));
      break;
    }
    case ActionKind::Receive: {
      std::vector<std::string> what;
      for (const Envelope& e : s.in_flight)
        if (e.to == a.agent)
          what.push_back(fmt::format("{} {}->{}", message_text(e), agent_name(e.from),
                                     agent_name(e.to)));
      text = fmt::format("receive all: {}", fmt::join(what, ", "));
      break;
    }
  }
  (void)m;
  if (!a.choices.empty()) text += fmt::format(" [choices {}]", fmt::join(a.choices, ","));
  return text;
}

std::string agent_text(const ObjectSortingModel& m, const WorldState& s, AgentId a) {
  const AgentState& g = s.agents[a];
  std::string text =
      fmt::format("{} {} at {}", agent_name(a), paper_name(g.phase), cell_name(g.pos));
  if (g.object != no_object) {
    const bool finder = m.world().finder(g.object) == a;
    text += fmt::format(" {} {}", is_reply(g.phase) ? "offered to help with" : "with",
                        object_name(g.object));
    if (finder && is_waiting(g.phase))
      text += fmt::format(" (finder, {} of {} partners accepted)", g.partners,
                          m.world().object(g.object).agents - 1);
  }
  return text;
}

std::string object_text(const ObjectSortingModel& m, const WorldState& s, ObjectId o) {
  const ObjectSpec& spec = m.world().object(o);
  const ObjectState& obj = s.objects[o];
  std::string group;
  int present = 0;
  for (std::size_t a = 0; a < s.agents.size(); ++a) {
    const AgentState& g = s.agents[a];
    if (g.object == o && (is_waiting(g.phase) || is_moving(g.phase))) {
      group += fmt::format("{}{}", group.empty() ? "" : ", ", agent_name(static_cast<AgentId>(a)));
      ++present;
    }
  }
  const std::string head = fmt::format("{} (n={}, {} -> {})", object_name(o), spec.agents,
                                       cell_name(spec.at), cell_name(spec.to));
  switch (obj.status) {
    case ObjectStatus::Unfound: return fmt::format("{} not found yet", head);
    case ObjectStatus::Waiting:
      return fmt::format("{} waiting at {}: {} of {} agents there ({})", head, cell_name(obj.pos),
                         present, spec.agents, group);
    case ObjectStatus::Carried:
      return fmt::format("{} carried, at {} by {}", head, cell_name(obj.pos), group);
    case ObjectStatus::Delivered: return fmt::format("{} delivered", head);
  }
  return head;
}

}  // namespace sortcheck::model
