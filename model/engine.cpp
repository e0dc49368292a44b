#include "model/engine.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>

#include "model/names.hpp"
#include "model/scheme_context.hpp"
#include "model/thread_scratch.hpp"

namespace sortcheck::model {

namespace {

[[nodiscard]] bool pair_less(const Envelope& a, const Envelope& b) {
  return a.to != b.to ? a.to < b.to : a.from < b.from;
}

[[nodiscard]] bool knows_all(const World& world, const WorldState& s, AgentId a) {
  const int words = world.sub_fin_words();
  for (int w = 0; w < words; ++w) {
    const int bits = std::min(64, world.agent_count() - 64 * w);
    const std::uint64_t full = bits == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1;
    if (s.sub_fin[a * words + w] != full) return false;
  }
  return true;
}

}  // namespace

void enqueue(std::vector<Envelope>& in_flight, const Envelope& e) {
  in_flight.insert(std::upper_bound(in_flight.begin(), in_flight.end(), e, pair_less), e);
}

// ---- messages --------------------------------------------------------------------------

void Engine::send(Envelope e) {
  if (queued_to(e.to) >= world_.inbox_capacity()) s_.overflow = true;  // Reported, never dropped.
  if (log_ != nullptr) log_->agents[e.from].sent.push_back(e);
  if (tally_ != nullptr) ++(*tally_)[static_cast<std::size_t>(e.kind)];
  if (buffer_)
    outbox_.push_back(e);
  else
    enqueue(s_.in_flight, e);
}

void Engine::broadcast(AgentId from, MessageKind kind, ObjectId object) {
  for (int to = 0; to < world_.agent_count(); ++to)
    if (to != from)
      send({.to = static_cast<AgentId>(to), .from = from, .kind = kind, .object = object});
}

int Engine::queued_to(AgentId to) {
  if (buffer_) {  // A tick's many sends: count once, then O(1) per send.
    if (queued_.empty()) {
      queued_.assign(s_.agents.size(), 0);
      for (const Envelope& m : s_.in_flight) ++queued_[m.to];
    }
    return queued_[to]++;
  }
  // In flight is sorted by receiver: a binary search, no allocation.
  const auto [first, last] =
      std::equal_range(s_.in_flight.begin(), s_.in_flight.end(), Envelope{.to = to},
                       [](const Envelope& a, const Envelope& b) { return a.to < b.to; });
  return static_cast<int>(last - first);
}

void Engine::flush_outbox() {
  s_.in_flight.insert(s_.in_flight.end(), outbox_.begin(), outbox_.end());
  std::stable_sort(s_.in_flight.begin(), s_.in_flight.end(),
                   pair_less);  // Keeps send order per pair.
  outbox_.clear();
}

void Engine::enter(AgentId a, Phase p) {
  if (is_waiting(s_.agents[a].phase) && !is_waiting(p)) {
    if (strategies_.scheme != nullptr) strategies_.scheme->on_stop_waiting(s_.agents[a].scheme);
    if (s_.monitors.on()) s_.monitors.waited[a] = 0;
  }
  s_.agents[a].phase = p;
  s_.agents[a].slack = 0;  // A new leg, if any, starts with its slack unused.
  // `nested-leave=forbidden`: free to leave again once the object it left for moves, or
  // once its offer is rejected (it joined no group).
  if (is_moving(p) || p == Phase::Returning || p == Phase::Idle || p == Phase::Searching)
    s_.agents[a].left = false;
  if (log_ != nullptr) log_->agents[a].phases.push_back(p);
}

void Engine::note_text(AgentId a, std::string_view module, std::string text) {
  log_->agents[a].module = module;
  log_->agents[a].notes.push_back(fmt::format("{}: {}", module, text));
}

bool Engine::knows_all_sub_fin(AgentId a) const { return knows_all(world_, s_, a); }

void Engine::set_sub_fin(AgentId a, AgentId finished) {
  s_.sub_fin[a * world_.sub_fin_words() + finished / 64] |= std::uint64_t{1} << (finished % 64);
}

LocalView local_view(const World& world, const Readings& readings, const WorldState& s, AgentId a) {
  const AgentState& me = s.agents[a];
  LocalView v{.self = a,
              .phase = me.phase,
              .pos = me.pos,
              .object = me.object,
              .agents_total = world.agent_count(),
              .readings = readings};
  if (me.object != no_object) {
    v.finder = world.finder(me.object) == a;
    v.object_agents = world.object(me.object).agents;
    v.object_priority = priority_of(world, me.object);
    if (!s.monitors.found_batch.empty()) v.object_batch = s.monitors.found_batch[me.object];
  }
  return v;
}

LocalView Engine::view_of(AgentId a) const {
  LocalView v = local_view(world_, readings_, s_, a);
  if (readings_.sorted_sequence == SortedSequence::Kept && s_.monitors.tracks_batches()) {
    found_.clear();
    for (int o = 0; o < world_.object_count(); ++o)
      if (s_.monitors.found_batch[o] > 0)
        found_.push_back(request_for(a, static_cast<ObjectId>(o)));
    v.found_large = found_;
  }
  return v;
}

HelpRequest Engine::request_for(AgentId a, ObjectId o) const {
  const ObjectSpec& spec = world_.object(o);
  return {.requester = world_.finder(o),
          .object = o,
          .at = spec.at,
          .agents = spec.agents,
          .distance = distance(s_.agents[a].pos, spec.at),
          .priority = object_priority(spec.at, spec.to),
          .batch = s_.monitors.tracks_batches() ? s_.monitors.found_batch[o] : 0,
          .object_waiting = s_.objects[o].status == ObjectStatus::Waiting};
}

// ---- communication module --------------------------------------------------------------

void Engine::hold_help(AgentId a, ObjectId o) {
  // A newer help from the same finder supersedes the older one: a finder waits on one
  // object at a time, so its earlier object is already moved (docs/model.md "Help queue").
  const AgentId requester = world_.finder(o);
  std::erase_if(s_.held, [&](const HeldHelp& h) {
    return h.agent == a && world_.finder(h.object) == requester;
  });
  const HeldHelp h{a, o};
  s_.held.insert(std::lower_bound(s_.held.begin(), s_.held.end(), h), h);
}

void Engine::drop_help(AgentId a, ObjectId o) {
  const auto it = std::lower_bound(s_.held.begin(), s_.held.end(), HeldHelp{a, o});
  if (it != s_.held.end() && it->agent == a && it->object == o) s_.held.erase(it);
}

void Engine::unexpected(const Envelope& e) {
  // Only a broken strategy gets here; the run ends in a reported violation.
  s_.protocol_error = true;
  note(e.to, "communication", [&] {
    return fmt::format("unexpected {} in {}", paper_name(e.kind),
                       paper_name(s_.agents[e.to].phase));
  });
}

void Engine::receive(const Envelope& e) {
  assert(e.kind != MessageKind::WillHelp);
  AgentState& me = s_.agents[e.to];
  if (log_ != nullptr) {
    log_->agents[e.to].received.push_back(e);
    log_->agents[e.to].module = "communication";
  }
  switch (e.kind) {
    case MessageKind::Help:
      // Lin & Hsu §3, when-help: queued until the agent is in a state that accepts help.
      if (me.phase != Phase::Finish) hold_help(e.to, e.object);
      break;
    case MessageKind::Accept:
      if (is_waiting(me.phase) && me.offered == e.object)
        return accepted_keeping_place(e.to, e.object);
      if (!is_reply(me.phase) || me.object != e.object) return unexpected(e);
      enter(e.to, me.phase == Phase::IReply ? Phase::IHelping : Phase::Helping);
      break;
    case MessageKind::Reject:
      if (is_waiting(me.phase) && me.offered == e.object) return rejected_keeping_place(e.to);
      if (!is_reply(me.phase) || me.object != e.object) return unexpected(e);
      enter(e.to, me.phase == Phase::SReply   ? Phase::Searching
                  : me.phase == Phase::RReply ? Phase::Returning
                                              : Phase::Idle);
      me.object = no_object;
      break;
    case MessageKind::SubFin:
      set_sub_fin(e.to, e.from);
      if (readings_.stale_help == StaleHelp::SubFin) {
        // `stale-help=sub-fin`: FIFO per pair, so every help held from e.from is older than
        // its sub-fin, sent once its own objects had left (Lin & Hsu §3: a subtask ends with
        // the sweep, and a finder sweeps on only after its object is moved).
        std::erase_if(s_.held, [&](const HeldHelp& h) {
          return h.agent == e.to && world_.finder(h.object) == e.from;
        });
      }
      if (!subtask_done(me.phase)) send({.to = e.from, .from = e.to, .kind = MessageKind::Busy});
      break;
    case MessageKind::Busy:
      if (me.phase == Phase::SubFinish) enter(e.to, Phase::Idle);
      break;
    case MessageKind::Blocked:
    case MessageKind::IsBlocked:
    case MessageKind::NotBlocked: {
      // The waiting scheme's own messages: only a set with one sends them.
      if (strategies_.scheme == nullptr) return unexpected(e);
      SchemeContext context(*this);
      strategies_.scheme->on_message(context, e);
      break;
    }
    case MessageKind::WillHelp: break;
  }
}

void Engine::accept_partner(AgentId finder, const Envelope& offer) {
  ++s_.agents[finder].partners;
  send({.to = offer.from, .from = finder, .kind = MessageKind::Accept, .object = offer.object});
}

void Engine::reject(AgentId finder, const Envelope& offer) {
  send({.to = offer.from, .from = finder, .kind = MessageKind::Reject, .object = offer.object});
}

void Engine::receive_offers(AgentId finder, std::span<const Envelope> offers) {
  AgentState& me = s_.agents[finder];
  if (log_ != nullptr) {
    auto& log = log_->agents[finder];
    log.received.insert(log.received.end(), offers.begin(), offers.end());
    log.module = "communication";
  }
  // The object it still gathers partners for: the one it waits at, or the one it left to
  // help another and will come back to (docs/model.md "Leaving a group").
  const bool waiting_finder =
      me.phase == Phase::Waiting && me.object != no_object && world_.finder(me.object) == finder;
  const ObjectId mine = waiting_finder ? me.object : me.own;
  // Reused across calls on this thread: an expansion allocates nothing here.
  ThreadScratch<std::vector<Envelope>> valid_scratch;
  ThreadScratch<std::vector<Offer>> list_scratch;
  ThreadScratch<std::vector<bool>> take_scratch;
  std::vector<Envelope>& valid = *valid_scratch;
  std::vector<Offer>& list = *list_scratch;
  std::vector<bool>& take = *take_scratch;
  valid.clear();
  for (const Envelope& e : offers) {
    if (mine != no_object && e.object == mine)
      valid.push_back(e);
    else
      reject(finder, e);  // Stale: that object no longer needs this agent.
  }
  if (valid.empty()) return;
  const Cell at = world_.object(mine).at;
  list.clear();
  for (const Envelope& e : valid) list.push_back({e.from, e.pos, distance(e.pos, at), e.waiting});
  const int slots = world_.object(mine).agents - 1 - me.partners;
  const PartnerChoice choice = strategies_.select_partners(view_of(finder), list, slots);
  assert(!choice.allowed.empty());
  const auto& chosen =
      choice.allowed[choice.allowed.size() > 1 ? chooser_.choose(choice.allowed.size()) : 0];
  take.assign(valid.size(), false);
  for (const std::uint16_t i : chosen) take[i] = true;
  for (std::size_t i = 0; i < valid.size(); ++i) {
    if (take[i])
      accept_partner(finder, valid[i]);
    else
      reject(finder, valid[i]);
  }
  note(finder, "communication", [&] {
    std::string accepted, rejected;
    for (std::size_t i = 0; i < valid.size(); ++i) {
      auto& names = take[i] ? accepted : rejected;
      names += fmt::format("{}{} (d={})", names.empty() ? "" : ", ", agent_name(list[i].helper),
                           list[i].distance);
    }
    return fmt::format("select-partner: accept {}{}, {}", accepted.empty() ? "none" : accepted,
                       rejected.empty() ? "" : "; reject " + rejected,
                       choice.allowed.size() > 1 ? "tie explored every way" : choice.rule);
  });
}

void Engine::expire_stale_helps(AgentId a) {
  // `stale-help=expire`, an oracle reading: the object no longer needs this agent once it
  // is carried or delivered, or once its finder has accepted every partner it needs.
  std::erase_if(s_.held, [&](const HeldHelp& h) {
    if (h.agent != a) return false;
    const AgentState& finder = s_.agents[world_.finder(h.object)];
    return s_.objects[h.object].status != ObjectStatus::Waiting ||
           finder.partners + 1 >= world_.object(h.object).agents;
  });
}

bool Engine::offer_help(AgentId a) {
  AgentState& me = s_.agents[a];
  if (readings_.stale_help == StaleHelp::Expire) expire_stale_helps(a);
  const auto first = std::lower_bound(s_.held.begin(), s_.held.end(), HeldHelp{a, 0});
  auto last = first;
  while (last != s_.held.end() && last->agent == a) ++last;
  // Figure 1: will-help goes out only from a state that awaits no reply, so each agent has
  // at most one offer open (docs/model.md "Capacity"; docs/reduction.md relies on it).
  if (is_reply(me.phase) || me.offered != no_object) return false;
  if (me.left && is_waiting(me.phase)) return false;  // `nested-leave=forbidden`.
  if (first == last || !strategies_.when_help(view_of(a))) return false;
  // A finder that left its object goes back to it before it helps anyone else: there the
  // scheme's rules for a waiting finder decide (docs/model.md "Leaving a group").
  if (me.own != no_object && !is_waiting(me.phase)) return false;
  ThreadScratch<std::vector<HelpRequest>> requests_scratch;  // Reused across calls.
  std::vector<HelpRequest>& requests = *requests_scratch;
  requests.clear();
  for (auto it = first; it != last; ++it) requests.push_back(request_for(a, it->object));
  const HelpChoice choice = strategies_.select_help(view_of(a), requests);
  if (choice.allowed.empty()) return false;  // Declined for now; the requests stay queued.
  const std::size_t pick =
      choice.allowed[choice.allowed.size() > 1 ? chooser_.choose(choice.allowed.size()) : 0];
  const HelpRequest chosen = requests[pick];
  s_.held.erase(first + static_cast<std::ptrdiff_t>(pick));
  if (log_ != nullptr) {
    std::string others;
    for (std::size_t i = 0; i < requests.size(); ++i)
      if (i != pick)
        others += fmt::format("{}{} (d={})", others.empty() ? " over " : ", ",
                              agent_name(requests[i].requester), requests[i].distance);
    note(a, "communication", [&] {
      return fmt::format("select-help: {}, {} (d={}){}{}", agent_name(chosen.requester),
                         choice.rule, chosen.distance, others,
                         choice.allowed.size() > 1 ? ", tie explored every way" : "");
    });
  }
  const bool from_waiting = is_waiting(me.phase);
  if (from_waiting && readings_.leave == Leave::WhenAccepted) {
    offer_keeping_place(a, chosen.requester, chosen.object);
    return true;
  }
  if (from_waiting) leave_voluntarily(a);
  send_will_help(a, chosen.requester, chosen.object, from_waiting);
  return true;
}

void Engine::leave_voluntarily(AgentId a) {
  leave_group(a);
  s_.agents[a].left = readings_.nested_leave == NestedLeave::Forbidden;
}

void Engine::offer_keeping_place(AgentId a, AgentId requester, ObjectId o) {
  // `leave=when-accepted`: the offer goes out, the agent stays in its group until answered.
  AgentState& me = s_.agents[a];
  me.offered = o;
  note(a, "communication", [&] {
    return fmt::format("keeps its place at {} until {} answers", object_name(me.object),
                       agent_name(requester));
  });
  send_offer(a, requester, o, true);
}

void Engine::send_offer(AgentId a, AgentId requester, ObjectId o, bool from_waiting) {
  drop_help(a, o);  // Answered, whether from the queue or from a deadlock resolution.
  if (s_.monitors.tracks_happens_before()) s_.monitors.answered |= std::uint64_t{1} << o;
  send({.to = requester,
        .from = a,
        .kind = MessageKind::WillHelp,
        .object = o,
        .pos = s_.agents[a].pos,
        .waiting = from_waiting});
}

void Engine::accepted_keeping_place(AgentId a, ObjectId o) {
  AgentState& me = s_.agents[a];
  const bool i_state = me.phase == Phase::IWaiting;
  me.offered = no_object;
  leave_voluntarily(a);
  me.object = o;
  enter(a, i_state ? Phase::IHelping : Phase::Helping);
}

void Engine::rejected_keeping_place(AgentId a) {
  AgentState& me = s_.agents[a];
  me.offered = no_object;
  // Its group may have filled while the answer was out: it moves now.
  const ObjectId o = me.object;
  const WaitingGroup group = waiting_at(o);
  if (!group.answer_out && group.size >= world_.object(o).agents) move_group(o);
}

Engine::WaitingGroup Engine::waiting_at(ObjectId o, AgentId except) const {
  WaitingGroup group;
  for (std::size_t b = 0; b < s_.agents.size(); ++b)
    if (b != except && is_waiting(s_.agents[b].phase) && s_.agents[b].object == o) {
      ++group.size;
      group.answer_out = group.answer_out || s_.agents[b].offered != no_object;
    }
  return group;
}

void Engine::send_will_help(AgentId a, AgentId requester, ObjectId o, bool from_waiting) {
  AgentState& me = s_.agents[a];
  // Figure 1: S-REPLY from SEARCHING, R-REPLY from RETURNING, I-REPLY from the I- states
  // and IDLE; an agent leaving WAITING takes R-REPLY, as it must go back if rejected.
  enter(a, me.phase == Phase::Searching                                 ? Phase::SReply
           : me.phase == Phase::Returning || me.phase == Phase::Waiting ? Phase::RReply
                                                                        : Phase::IReply);
  me.object = o;
  send_offer(a, requester, o, from_waiting);
}

// ---- search module ---------------------------------------------------------------------

void Engine::find(AgentId a, ObjectId o) {
  AgentState& me = s_.agents[a];
  ObjectState& obj = s_.objects[o];
  const int n = world_.object(o).agents;
  me.object = o;
  me.partners = 0;
  if (n == 1) {
    enter(a, Phase::Moving);
    obj.status = ObjectStatus::Carried;
    note(a, "search",
         [&] { return fmt::format("found small {} at {}", object_name(o), cell_name(me.pos)); });
  } else {
    enter(a, Phase::Waiting);
    obj.status = ObjectStatus::Waiting;
    if (s_.monitors.tracks_batches()) s_.monitors.found_batch[o] = s_.monitors.batches + 1;
    if (s_.monitors.tracks_happens_before()) s_.monitors.answered_at_find[o] = s_.monitors.answered;
    note(a, "search", [&] {
      return fmt::format("found large {} (n={}) at {}, broadcasts help", object_name(o), n,
                         cell_name(me.pos));
    });
    broadcast(a, MessageKind::Help, o);
  }
}

bool Engine::search(AgentId a) {
  AgentState& me = s_.agents[a];
  const auto& sweep = world_.sweep(a);
  const ObjectId o = world_.object_at(me.pos);
  if (o != no_object && s_.objects[o].status == ObjectStatus::Unfound) {
    find(a, o);
  } else if (me.sweep + 1 < sweep.size()) {
    me.pos = sweep[++me.sweep];
  } else {
    enter(a, Phase::SubFinish);
    set_sub_fin(a, a);
    note(a, "search", "subarea swept, broadcasts sub-fin");
    broadcast(a, MessageKind::SubFin, no_object);
  }
  return true;
}

// ---- motion module ---------------------------------------------------------------------

bool Engine::linger(AgentId a) {
  // `travel-slack` J: MTT is the maximum travel time (Lin & Hsu §4.1), so a leg may take up
  // to J units more than its Manhattan distance; each unit may be one of them.
  AgentState& me = s_.agents[a];
  if (me.slack >= readings_.travel_slack || chooser_.choose(2) == 0) return false;
  ++me.slack;
  note(a, "motion", [&] {
    return fmt::format("lingers on the way ({} of {} extra units)", me.slack,
                       readings_.travel_slack);
  });
  return true;
}

bool Engine::travel_to_help(AgentId a) {
  AgentState& me = s_.agents[a];
  const bool done = subtask_done(me.phase);
  const ObjectSpec& spec = world_.object(me.object);
  if (s_.objects[me.object].status != ObjectStatus::Waiting) {
    // Only reachable when a strategy accepts more partners than needed: the group left.
    note(a, "motion", [&] { return fmt::format("{} is gone, goes back", object_name(me.object)); });
    enter(a, with_subtask(Phase::Returning, done));
    me.object = no_object;
    return true;
  }
  if (linger(a)) return true;
  me.pos = step_toward(me.pos, spec.at);
  if (me.pos == spec.at) join_group(a, me.object, done);
  return true;
}

void Engine::join_group(AgentId a, ObjectId o, bool done) {
  AgentState& me = s_.agents[a];
  const ObjectSpec& spec = world_.object(o);
  me.object = o;
  const WaitingGroup others = waiting_at(o, a);
  const int group = 1 + others.size;
  const bool answer_out = others.answer_out;  // A member's offer holds the group.
  if (group < spec.agents || answer_out) {
    enter(a, with_subtask(Phase::Waiting, done));
    note(a, "motion", [&] {
      return fmt::format("at {}, group {} of {}{}", object_name(o), group, spec.agents,
                         answer_out ? ", held by an offer awaiting its answer" : "");
    });
    return;
  }
  enter(a, with_subtask(Phase::Moving, done));
  move_group(o);
  note(a, "motion", [&] {
    return fmt::format("at {}, group complete ({} of {})", object_name(o), group, spec.agents);
  });
}

void Engine::move_group(ObjectId o) {
  // Group complete at the object: all of it starts moving (Lin & Hsu §3, Fig. 1).
  for (std::size_t b = 0; b < s_.agents.size(); ++b)
    if (is_waiting(s_.agents[b].phase) && s_.agents[b].object == o)
      enter(static_cast<AgentId>(b), with_subtask(Phase::Moving, subtask_done(s_.agents[b].phase)));
  s_.objects[o].status = ObjectStatus::Carried;
}

bool Engine::travel_back(AgentId a) {
  AgentState& me = s_.agents[a];
  if (linger(a)) return true;
  if (me.own != no_object) {
    // A finder that left its object to help goes back to it (docs/model.md "Leaving a
    // group"). Its partners cannot move it without it, so it is still waiting there.
    const ObjectId o = me.own;
    assert(s_.objects[o].status == ObjectStatus::Waiting);
    const Cell at = world_.object(o).at;
    me.pos = step_toward(me.pos, at);
    if (me.pos == at) {
      me.own = no_object;
      join_group(a, o, false);
    }
    return true;
  }
  const Cell home = world_.sweep(a)[me.sweep];
  me.pos = step_toward(me.pos, home);
  if (me.pos == home) enter(a, Phase::Searching);
  return true;
}

bool Engine::carry(ObjectId o) {
  ObjectState& obj = s_.objects[o];
  if (obj.status != ObjectStatus::Carried) return false;
  const Cell to = world_.object(o).to;
  obj.pos = step_toward(obj.pos, to);
  const bool delivered = obj.pos == to;
  if (delivered) obj.status = ObjectStatus::Delivered;
  for (std::size_t a = 0; a < s_.agents.size(); ++a) {
    AgentState& member = s_.agents[a];
    if (!is_moving(member.phase) || member.object != o) continue;
    member.pos = obj.pos;
    if (!delivered) continue;
    enter(static_cast<AgentId>(a), with_subtask(Phase::Returning, subtask_done(member.phase)));
    drop_help(static_cast<AgentId>(a), o);  // It moved o itself: a queued help(o) is stale.
    member.object = no_object;
    if (member.own == no_object) member.partners = 0;  // Else they count for its own object.
    note(static_cast<AgentId>(a), "motion",
         [&] { return fmt::format("delivered {} at {}", object_name(o), cell_name(to)); });
  }
  return true;
}

// ---- one agent's time unit -------------------------------------------------------------

bool Engine::may_step(const World& world, const StrategyTable& strategies, const Readings& readings,
                      const WorldState& s, AgentId a) {
  // `step` without its effects, up to select-help: the conditions under which it acts.
  const AgentState& me = s.agents[a];
  switch (me.phase) {
    case Phase::Searching:
    case Phase::Helping:
    case Phase::IHelping:
    case Phase::Returning:
    case Phase::IReturning: return true;
    case Phase::Finish: return false;
    case Phase::SubFinish:
    case Phase::Idle:
      if (knows_all(world, s, a)) return true;
      break;
    case Phase::Waiting:
    case Phase::IWaiting:
      if (s.monitors.on() && s.monitors.waited[a] < world.deadlock_timeout())
        return true;  // count_waiting.
      if (strategies.scheme != nullptr && strategies.scheme->may_wait(me.scheme))
        return true;  // The waiting scheme's step.
      break;
    default: break;
  }
  // Otherwise only offer_help can act: a queued help, no reply awaited, no own object to go
  // back to first, and when-help agrees.
  if (is_reply(me.phase) || me.offered != no_object ||
      (me.own != no_object && !is_waiting(me.phase)))
    return false;
  const auto it = std::lower_bound(s.held.begin(), s.held.end(), HeldHelp{a, 0});
  return it != s.held.end() && it->agent == a &&
         strategies.when_help(local_view(world, readings, s, a));
}

bool Engine::count_waiting(AgentId a) {
  if (!s_.monitors.on()) return false;
  // Theorem 1's threshold: beyond it the count changes no verdict.
  const std::uint32_t cap = world_.deadlock_timeout();
  std::uint32_t& waited = s_.monitors.waited[a];
  if (waited >= cap) return false;
  if (++waited == cap) s_.monitors.reached[a] = 1;
  return true;
}

bool Engine::step(AgentId a) {
  AgentState& me = s_.agents[a];
  if ((me.phase == Phase::SubFinish || me.phase == Phase::Idle) && knows_all_sub_fin(a)) {
    enter(a, Phase::Finish);
    note(a, "communication", "sub-fin known from all agents: task finished");
    return true;
  }
  if (offer_help(a)) return true;
  switch (me.phase) {
    case Phase::Searching: return search(a);
    case Phase::Helping:
    case Phase::IHelping: return travel_to_help(a);
    case Phase::Returning: return travel_back(a);
    case Phase::IReturning: enter(a, Phase::Idle); return true;  // Stays put.
    case Phase::Waiting:
    case Phase::IWaiting: {
      if (scheme_off_) return false;
      const bool counted = count_waiting(a);
      if (strategies_.scheme == nullptr) return counted;
      SchemeContext context(*this);
      return strategies_.scheme->on_waiting(context, a) || counted;
    }
    default: return false;
  }
}

}  // namespace sortcheck::model
