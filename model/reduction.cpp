/// Partial-order reduction for async semantics: stubborn sets (Valmari 1990; Godefroid 1996),
/// computed state by state. docs/reduction.md gives the independence relation and why
/// each rule below is needed; the checker adds the cycle proviso (C3).
///
/// Three kinds of candidate set, tried in this order, the first that passes is taken:
///  - {carry(o)}: a group's move commutes with everything its members can still receive;
///  - {deliver(i <- k)} of a message that only leaves the inbox;
///  - A_i, every enabled action of one agent i (its step and the deliveries into it),
///    when nothing another agent can do, and no message that may still arrive at i over a
///    channel empty now, can change what those actions do (the trap of docs/reduction.md).
/// Every rule is checked on the successors themselves where it can be (which agents,
/// objects and channels an action changed), so a change in the engine that widens an
/// action's footprint makes the set ineligible instead of unsound.

#include <algorithm>
#include <cassert>

#include "model/engine.hpp"
#include "model/object_sorting_model.hpp"
#include "model/thread_scratch.hpp"

namespace sortcheck::model {

namespace {

[[nodiscard]] bool sent_sub_fin(const World& world, const WorldState& s, AgentId k) {
  const int words = world.sub_fin_words();
  return ((s.sub_fin[k * words + k / 64] >> (k % 64)) & 1u) != 0;
}

/// may_leave's lists, reused across calls on one thread.
struct LeaveScratch {
  std::vector<ObjectId> objects;
  std::vector<AgentId> finders;
  std::vector<std::vector<ObjectId>> by_finder;  ///< The first finders.size() are in use.
  std::vector<std::size_t> pick;
  std::vector<HelpRequest> requests;
};

/// Messages that may still arrive at agent i, before any of its own actions, over a channel
/// k -> i that is empty now (a non-empty channel's next message is already in A_i).
struct Arrivals {
  bool help = false;       ///< Some such k has a large object still unfound in its subarea.
  bool sub_fin = false;    ///< Some such k has not broadcast sub-fin yet.
  bool busy = false;       ///< i has broadcast sub-fin: busy replies may follow.
  bool reply = false;      ///< i awaits accept/reject and its requester's channel is empty.
  bool detection = false;  ///< blocked, is-blocked, not-blocked: a set with a waiting scheme.
};

/// What the scenario fixes and every state shares, computed once per state (cheap: O(N+M)).
struct Facts {
  std::vector<bool> unfound_large;  ///< Per agent: it can still find a large object.
  std::vector<std::uint8_t> channel;  ///< [to * N + from]: 1 if a message is in flight.
};

[[nodiscard]] Facts facts_of(const World& world, const WorldState& s) {
  const auto n = static_cast<std::size_t>(world.agent_count());
  Facts f{std::vector<bool>(n, false), std::vector<std::uint8_t>(n * n, 0)};
  for (int o = 0; o < world.object_count(); ++o)
    if (world.object(static_cast<ObjectId>(o)).agents > 1 &&
        s.objects[o].status == ObjectStatus::Unfound)
      f.unfound_large[world.finder(static_cast<ObjectId>(o))] = true;
  for (const Envelope& e : s.in_flight) f.channel[e.to * n + e.from] = 1;
  return f;
}

/// True if, in `next`, nothing changed but what `owners` may change: their own agent
/// states and held helps, the objects `objects_ok` allows, and messages sent by `senders`
/// or the one message `popped` (from the front of its channel).
template <class AgentOk, class ObjectOk, class SenderOk>
[[nodiscard]] bool footprint_within(const WorldState& s, const WorldState& next, AgentOk agent_ok,
                                    ObjectOk object_ok, SenderOk sender_ok, const Envelope* popped,
                                    int sub_fin_words) {
  if (next.agents.size() != s.agents.size()) return false;
  for (std::size_t a = 0; a < s.agents.size(); ++a)
    if (!agent_ok(a) && !(next.agents[a] == s.agents[a])) return false;
  for (std::size_t o = 0; o < s.objects.size(); ++o)
    if (!object_ok(o) && !(next.objects[o] == s.objects[o])) return false;
  for (std::size_t a = 0; a < s.agents.size(); ++a) {
    if (agent_ok(a)) continue;
    for (int w = 0; w < sub_fin_words; ++w)
      if (next.sub_fin[a * sub_fin_words + w] != s.sub_fin[a * sub_fin_words + w]) return false;
  }
  auto others_held = [&](const WorldState& x) {
    std::vector<HeldHelp> out;
    for (const HeldHelp& h : x.held)
      if (!agent_ok(h.agent)) out.push_back(h);
    return out;
  };
  if (others_held(s) != others_held(next)) return false;
  // Messages: those of `next` not sent by a sender, after removing `popped` from `s`.
  std::vector<Envelope> before, after;
  bool skipped = popped == nullptr;
  for (const Envelope& e : s.in_flight) {
    if (!skipped && e == *popped) {
      skipped = true;
      continue;
    }
    if (!sender_ok(e.from)) before.push_back(e);
  }
  for (const Envelope& e : next.in_flight)
    if (!sender_ok(e.from)) after.push_back(e);
  return skipped && before == after;
}

using Successors = std::span<const std::pair<Action, WorldState>>;

/// The message `deliver(a.agent <- a.peer)` takes: the front of that pair's channel.
[[nodiscard]] const Envelope& front_of(const WorldState& s, const Action& a) {
  return *std::find_if(s.in_flight.begin(), s.in_flight.end(), [&](const Envelope& e) {
    return e.to == a.agent && e.from == a.peer;
  });
}

}  // namespace

std::vector<bool> inboxes_that_cannot_overflow(const World& world,
                                               const StrategyTable& strategies) {
  const auto n = static_cast<std::size_t>(world.agent_count());
  // A waiting scheme's messages repeat (detection's probes and blocked rounds): no bound.
  if (strategies.scheme != nullptr && strategies.scheme->unbounded_messages)
    return std::vector<bool>(n, false);
  std::vector<int> large(n, 0);
  for (int o = 0; o < world.object_count(); ++o)
    if (world.object(static_cast<ObjectId>(o)).agents > 1)
      ++large[world.finder(static_cast<ObjectId>(o))];
  long all = 0;
  for (std::size_t k = 0; k < n; ++k) all += large[k] + 4;
  std::vector<bool> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = all - (large[i] + 4) <= world.inbox_capacity();
  return out;
}

bool partners_within_slots(const StrategyTable& strategies) {
  for (int size = 1; size <= 4; ++size)
    for (int slots = 0; slots <= 3; ++slots)
      for (int variant = 0; variant < 4; ++variant) {
        std::vector<Offer> offers;
        for (int k = 0; k < size; ++k)
          offers.push_back({.helper = static_cast<AgentId>(k + 1),
                            .pos = {k, variant},
                            .distance = variant % 2 == 0 ? k + 1 : size - k,
                            .waiting = (k + variant) % 3 == 0});
        const LocalView me{.self = 0, .phase = Phase::Waiting, .object = 0, .agents_total = size + 1,
                           .finder = true, .object_agents = slots + 1};
        for (const auto& set : strategies.select_partners(me, offers, slots).allowed)
          if (static_cast<int>(set.size()) > slots) return false;
      }
  return true;
}

bool ObjectSortingModel::reduction_applies(const ModelOptions& options, std::uint32_t reads) {
  // `stale-help=expire` lets a step read other agents' state (its oracle), and under
  // `leave=when-accepted` the answer to a waiting agent's offer can complete its group:
  // the sets' rules cover neither, so no set is known to be safe; nor `nested-leave=forbidden`,
  // whose flag the rules for a waiting agent's leaving do not read. `delivery=inbox` takes
  // many channels in one action: the sets' dependency rules are written per channel.
  // `detection=ideal` reads every agent, but its declaring step is enabled only where no
  // other action is, so no action outside a set (whose key action stays enabled) can be
  // one: docs/reduction.md "The ideal detector".
  return options.semantics == Semantics::Async && !options.monitors &&
         options.readings.stale_help == StaleHelp::Keep &&
         options.readings.leave == Leave::Immediate &&
         options.readings.nested_leave == NestedLeave::Allowed &&
         options.readings.delivery == Delivery::One && (reads & ~reduction_safe_reads) == 0;
}

bool ObjectSortingModel::reduction_applies(std::uint32_t reads) const {
  return reduction_applies(options_, reads);
}

/// The successors built while a stubborn set is chosen, by candidate action. Kept on the
/// thread from one expansion to the next, so building them reuses the states' storage.
struct ObjectSortingModel::SuccessorMemo {
  struct Slot {
    std::vector<std::pair<Action, WorldState>> items;  ///< The first `used` are current.
    std::size_t used = 0;
    bool built = false;
  };
  std::vector<Action> candidates;  ///< The state's actions before their choices.
  std::vector<Slot> slots;         ///< By candidate.
  std::vector<std::size_t> chosen;  ///< The set's candidates, by index.

  void reset(std::size_t count) {
    if (slots.size() < count) slots.resize(count);
    for (std::size_t k = 0; k < count; ++k) slots[k].used = 0, slots[k].built = false;
    chosen.clear();
  }
  void add(std::size_t k, const Action& a, const WorldState& t) {
    Slot& slot = slots[k];
    if (slot.used < slot.items.size()) {
      slot.items[slot.used].first = a;
      slot.items[slot.used].second = t;  // Reuses the storage of an earlier expansion's state.
    } else {
      slot.items.emplace_back(a, t);
    }
    ++slot.used;
  }
  [[nodiscard]] Successors of(std::size_t k) const {
    return {slots[k].items.data(), slots[k].used};
  }
};

bool ObjectSortingModel::stubborn_set(const State& s, std::uint32_t reads,
                                      SuccessorMemo& memo) const {
  if (s.overflow || s.protocol_error) return false;
  const auto n = static_cast<std::size_t>(world_.agent_count());
  std::vector<Action>& all = memo.candidates;
  all.clear();
  candidates(s, all);
  const Facts f = facts_of(world_, s);
  const int words = world_.sub_fin_words();
  // Each candidate's successors are built once, for the checks and for the set's visit.
  memo.reset(all.size());
  auto index_of = [&](const Action& a) {
    const auto k = static_cast<std::size_t>(&a - all.data());
    assert(k < all.size());
    return k;
  };
  auto successors_of = [&](const Action& a) -> Successors {
    const std::size_t k = index_of(a);
    if (!memo.slots[k].built) {
      expand(s, a, [&](const Action& r, const State& t) { memo.add(k, r, t); });
      memo.slots[k].built = true;
    }
    return memo.of(k);
  };
  auto take = [&](const Action& a) { memo.chosen.push_back(index_of(a)); };
  auto when_help = [&](AgentId a) { return strategies_.when_help(local_view(world_, options_.readings, s, a)); };
  // Whether waiting agent k could leave its group (Lin & Hsu §4.2: a waiting agent helps
  // another): when-help admits its state, and select-help takes some set of the helps it
  // may hold, now or later (those held, those in flight to it, and one per large object
  // unfound). A newer help from a finder replaces the older one (Engine::hold_help), so a
  // set it may hold has at most one help per finder: only such sets are asked, and no
  // strategy is shown a queue the engine cannot build (find_feasible_sequence refuses two
  // objects of one finder, or more objects than agents).
  auto may_leave = [&](AgentId k) {
    if (!when_help(k)) return false;
    const LocalView view = local_view(world_, options_.readings, s, k);
    ThreadScratch<LeaveScratch> scratch;  // Reused across calls: no allocation per agent.
    auto& [objects, finders, by_finder, pick, requests] = *scratch;
    objects.clear();
    for (const HeldHelp& h : s.held)
      if (h.agent == k) objects.push_back(h.object);
    for (const Envelope& e : s.in_flight)
      if (e.to == k && e.kind == MessageKind::Help) objects.push_back(e.object);
    for (int o = 0; o < world_.object_count(); ++o)
      if (world_.object(static_cast<ObjectId>(o)).agents > 1 &&
          s.objects[o].status == ObjectStatus::Unfound && world_.finder(static_cast<ObjectId>(o)) != k)
        objects.push_back(static_cast<ObjectId>(o));
    std::sort(objects.begin(), objects.end());
    objects.erase(std::unique(objects.begin(), objects.end()), objects.end());
    // The candidates by finder (by_finder's first finders.size() lists); a set picks none or
    // one of each finder's.
    finders.clear();
    for (const ObjectId o : objects) {
      const AgentId j = world_.finder(o);
      const auto at = std::find(finders.begin(), finders.end(), j);
      if (at == finders.end()) {
        finders.push_back(j);
        if (by_finder.size() < finders.size()) by_finder.emplace_back();
        by_finder[finders.size() - 1].assign(1, o);
      } else {
        by_finder[static_cast<std::size_t>(at - finders.begin())].push_back(o);
      }
    }
    std::uint64_t sets = 1;
    for (std::size_t b = 0; b < finders.size(); ++b) {
      sets *= by_finder[b].size() + 1;
      if (sets > 1024) return true;  // Too many sets to try: assume it may.
    }
    pick.assign(finders.size(), 0);  // 0: none; c: choices[c - 1].
    for (std::uint64_t set = 1; set < sets; ++set) {
      for (std::size_t b = 0; b < pick.size() && ++pick[b] > by_finder[b].size(); ++b) pick[b] = 0;
      requests.clear();
      for (std::size_t b = 0; b < pick.size(); ++b) {
        if (pick[b] == 0) continue;
        const ObjectId id = by_finder[b][pick[b] - 1];
        const ObjectSpec& o = world_.object(id);
        requests.push_back({world_.finder(id), id, o.at, o.agents, distance(s.agents[k].pos, o.at),
                            object_priority(o.at, o.to)});
      }
      // In the engine's order: a queue is kept sorted by object.
      std::sort(requests.begin(), requests.end(),
                [](const HelpRequest& a, const HelpRequest& b) { return a.object < b.object; });
      if (!strategies_.select_help(view, requests).allowed.empty()) return true;
    }
    return false;
  };

  // ---- {carry(o)} ----------------------------------------------------------------------
  for (const Action& a : all) {
    if (a.kind != ActionKind::Carry) continue;
    const auto o = static_cast<ObjectId>(a.agent);
    std::vector<bool> member(n, false);
    bool ok = true;
    for (std::size_t m = 0; m < n && ok; ++m) {
      const AgentState& g = s.agents[m];
      if (g.object != o) continue;
      member[m] = is_moving(g.phase);
      // Another agent committed to o (a broken select-partner): its move and o's delivery
      // interact. A member that could offer help reads its position, which carry changes.
      if (!member[m] || when_help(static_cast<AgentId>(m))) ok = false;
    }
    // A help(o) still to arrive at a member would be dropped on delivery by one order only.
    for (const Envelope& e : s.in_flight)
      if (e.kind == MessageKind::Help && e.object == o && member[e.to]) ok = false;
    if (!ok) continue;
    const Successors succ = successors_of(a);
    if (succ.size() != 1) continue;
    const bool local = footprint_within(
        s, succ[0].second, [&](std::size_t m) { return member[m]; },
        [&](std::size_t x) { return x == o; }, [](std::size_t) { return false; }, nullptr, words);
    if (!local) continue;
    take(a);
    return true;
  }

  // ---- {deliver(i <- k)} of a message that only leaves the inbox -----------------------
  // A sub-fin into an agent whose subtask is done (no busy answer, whatever the order; the
  // only reader of the bit, FINISH, waits for this very bit), a busy that finds no
  // SUB-FINISH (SUB-FINISH is entered once), a help into FINISH (ignored), a will-help for
  // an object that no longer gathers partners (stale forever: rejected in any order). Each
  // changes nothing another action reads; the delivery frees an inbox place, so the
  // inbox bound must make overflow impossible.
  for (const Action& a : all) {
    if (a.kind != ActionKind::Deliver) continue;
    const AgentId i = a.agent;
    const AgentState& me = s.agents[i];
    const Envelope& e = front_of(s, a);
    const bool gathering = (me.phase == Phase::Waiting && me.object == e.object &&
                            world_.finder(e.object) == i) ||
                           me.own == e.object;
    const bool passive =
        (e.kind == MessageKind::SubFin && subtask_done(me.phase)) ||
        (e.kind == MessageKind::Busy && me.phase != Phase::SubFinish) ||
        (e.kind == MessageKind::Help && me.phase == Phase::Finish) ||
        (e.kind == MessageKind::WillHelp && !gathering);
    if (!passive || !inbox_cannot_overflow_[i]) continue;
    const Successors succ = successors_of(a);
    if (succ.size() != 1) continue;
    const bool local = footprint_within(
        s, succ[0].second, [&](std::size_t x) { return x == i; },
        [](std::size_t) { return false; }, [&](std::size_t k) { return k == i; }, &e, words);
    if (!local) continue;
    take(a);
    return true;
  }

  // ---- A_i: every enabled action of one agent --------------------------------------------
  const std::size_t enabled_total = [&] {
    std::size_t count = 0;
    for (const Action& a : all)
      if (a.kind != ActionKind::Step || Engine::may_step(world_, strategies_, options_.readings, s, a.agent)) ++count;
    return count;
  }();
  // Smaller sets first; ties by agent id.
  std::vector<std::pair<std::size_t, AgentId>> order;
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t size = Engine::may_step(world_, strategies_, options_.readings, s, static_cast<AgentId>(i)) ? 1 : 0;
    for (std::size_t k = 0; k < n; ++k) size += f.channel[i * n + k];
    if (size > 0) order.push_back({size, static_cast<AgentId>(i)});
  }
  std::sort(order.begin(), order.end());
  for (const auto& [size, agent] : order) {
    const AgentId i = agent;  // A variable: lambdas capture it (clang before 16 rejects bindings).
    if (size >= enabled_total) break;  // Not smaller than a full expansion.
    const AgentState& me = s.agents[i];
    // Others write a moving agent (carries) and a waiting one (a join that completes its
    // group, a partner that leaves its finder). A waiting finder that cannot leave is
    // reducible while its group cannot complete before it acts (too few agents waiting,
    // helping or accepted) and no partner can leave; offers for its object that may still
    // arrive compete with those delivered here, so then none may be. Under a waiting
    // scheme no waiting agent is: a blocked message that may still arrive changes its step.
    if (is_moving(me.phase)) continue;
    bool mine_offers_may_arrive = false;
    if (is_waiting(me.phase)) {
      const ObjectId o = me.object;
      if (strategies_.scheme != nullptr || world_.finder(o) != i || may_leave(i)) continue;
      int committed = 0;
      bool leaver = false;
      for (std::size_t k = 0; k < n; ++k) {
        const AgentState& g = s.agents[k];
        if (g.object != o) continue;
        if (is_waiting(g.phase) || is_helping(g.phase)) ++committed;
        if (k != i && is_waiting(g.phase) && may_leave(static_cast<AgentId>(k))) leaver = true;
      }
      for (const Envelope& e : s.in_flight)
        if (e.kind == MessageKind::Accept && e.object == o) ++committed;
      if (leaver || committed >= world_.object(o).agents) continue;
      for (std::size_t k = 0; k < n && !mine_offers_may_arrive; ++k) {
        if (k == i || f.channel[i * n + k] != 0) continue;
        const bool holds =
            std::binary_search(s.held.begin(), s.held.end(), HeldHelp{static_cast<AgentId>(k), o});
        const bool coming = std::any_of(s.in_flight.begin(), s.in_flight.end(), [&](const Envelope& e) {
          return e.to == k && e.kind == MessageKind::Help && e.object == o;
        });
        mine_offers_may_arrive = holds || coming;
      }
    }
    // A finder that left its object (own) still gathers partners for it: a partner waiting
    // there that leaves lowers its count, so none may; offers for it that may still
    // arrive compete with those delivered here and may meet a different step of i.
    bool own_offers_may_arrive = false;
    if (me.own != no_object) {
      if (strategies_.scheme != nullptr) continue;
      const bool leaver = std::any_of(s.agents.begin(), s.agents.end(), [&](const AgentState& k) {
        return &k != &me && is_waiting(k.phase) && k.object == me.own &&
               may_leave(static_cast<AgentId>(&k - s.agents.data()));
      });
      if (leaver) continue;
      for (std::size_t k = 0; k < n && !own_offers_may_arrive; ++k) {
        if (k == i || f.channel[i * n + k] != 0) continue;
        const bool holds = std::binary_search(s.held.begin(), s.held.end(),
                                              HeldHelp{static_cast<AgentId>(k), me.own});
        const bool coming = std::any_of(s.in_flight.begin(), s.in_flight.end(), [&](const Envelope& e) {
          return e.to == k && e.kind == MessageKind::Help && e.object == me.own;
        });
        own_offers_may_arrive = holds || coming;
      }
    }
    Arrivals may;
    for (std::size_t k = 0; k < n; ++k) {
      if (k == i || f.channel[i * n + k] != 0) continue;
      may.help = may.help || f.unfound_large[k];
      may.sub_fin = may.sub_fin || !sent_sub_fin(world_, s, static_cast<AgentId>(k));
    }
    may.busy = sent_sub_fin(world_, s, i);
    may.reply = is_reply(me.phase) && me.object != no_object &&
                f.channel[i * n + world_.finder(me.object)] == 0;
    may.detection = strategies_.scheme != nullptr;
    const bool reads_help = when_help(i);
    const bool finishing_phase = me.phase == Phase::SubFinish || me.phase == Phase::Idle;
    // A helper's arrival joins the group at its object and may complete it, writing the
    // members. That commutes with the others' arrivals (whoever comes last completes it,
    // the same group moves) but not with a member leaving, nor with a partner accepted
    // beyond the group (select-partner has filled every slot: none can be).
    const ObjectId target = is_helping(me.phase)                               ? me.object
                            : me.phase == Phase::Returning && me.own != no_object ? me.own
                                                                                  : no_object;
    // While select-partner still has slots open, no group completes without i: the finder
    // and its partners (i among them) are fewer than n, so i's arrival only makes it wait,
    // whoever else arrives or leaves first.
    const bool slots_open =
        target != no_object && partners_within_slots_ &&
        s.agents[world_.finder(target)].partners + 1 < world_.object(target).agents;
    const bool group_settled =
        target != no_object && !may.detection && partners_within_slots_ &&
        s.agents[world_.finder(target)].partners + 1 == world_.object(target).agents &&
        std::none_of(s.agents.begin(), s.agents.end(), [&](const AgentState& k) {
          return &k != &me && is_waiting(k.phase) && k.object == target &&
                 may_leave(static_cast<AgentId>(&k - s.agents.data()));
        });

    std::vector<const Action*> set;
    bool ok = true;
    bool has_delivery = false;
    bool delivers_read = false;  // A delivery of help, sub-fin, busy or a detection message.
    bool delivers_sub_fin = false;  // FINISH waits for it, so cannot come first.
    bool delivers_help = false;
    bool step_enabled = false;
    for (const Action& a : all) {
      if (a.agent != i || a.kind == ActionKind::Carry) continue;
      if (a.kind == ActionKind::Deliver) has_delivery = true;
      const Successors succ = successors_of(a);
      if (succ.empty()) continue;  // A no-op step: disabled.
      set.push_back(&a);
      const Envelope* popped = nullptr;
      if (a.kind == ActionKind::Deliver) {
        popped = &front_of(s, a);
        delivers_read = delivers_read || popped->kind != MessageKind::WillHelp;
        delivers_sub_fin = delivers_sub_fin || popped->kind == MessageKind::SubFin;
        delivers_help = delivers_help || popped->kind == MessageKind::Help;
        if (own_offers_may_arrive && popped->kind == MessageKind::WillHelp &&
            popped->object == me.own)
          ok = false;
        if (mine_offers_may_arrive && popped->kind == MessageKind::WillHelp &&
            popped->object == me.object)
          ok = false;
      } else {
        step_enabled = true;
        if (own_offers_may_arrive || is_waiting(me.phase)) ok = false;
      }
      for (const auto& [resolved, t] : succ) {
        const AgentState& after = t.agents[i];
        const bool joins = a.kind == ActionKind::Step && target != no_object &&
                           (is_waiting(after.phase) || is_moving(after.phase));
        // Only i, the objects it finds, and its own sends; joining, the group it joins.
        const bool local = footprint_within(
            s, t,
            [&](std::size_t x) {
              return x == i || (joins && is_waiting(s.agents[x].phase) &&
                                s.agents[x].object == target);
            },
            [&](std::size_t o) {
              return s.objects[o].status == ObjectStatus::Unfound || (joins && o == target);
            },
            [&](std::size_t k) { return k == i; }, popped, words);
        if (!local) ok = false;
        if (a.kind != ActionKind::Step) continue;
        if (joins && !group_settled &&
            !(slots_open && !may.detection && is_waiting(after.phase) &&
              footprint_within(
                  s, t, [&](std::size_t x) { return x == i; }, [](std::size_t) { return false; },
                  [&](std::size_t k) { return k == i; }, popped, words)))
          ok = false;
        // A helper whose object left without it lowers the object's commitments, which can
        // make groups_within_need true again (C2).
        if (is_helping(me.phase) && !is_helping(after.phase) && !joins) ok = false;
        if (after.phase == Phase::Finish &&
            ((reads & kReadsFinished) != 0 || may.help || may.detection))
          ok = false;  // Visible; a help after FINISH is ignored; is-blocked is not answered.
        if (may.help && reads_help) ok = false;  // A help arriving first is answered first.
        if (may.sub_fin &&
            (finishing_phase || subtask_done(me.phase) != subtask_done(after.phase)))
          ok = false;  // The step reads the sub-fin bits, or changes whether i answers busy.
        if (may.busy && me.phase == Phase::SubFinish) ok = false;  // busy: SUB-FINISH -> IDLE.
        if (may.reply) ok = false;  // accept/reject changes the phase the step acts in.
        if (may.detection && (is_waiting(after.phase) || after.phase == Phase::Finish))
          ok = false;  // blocked and is-blocked are read by waiting (and finished) agents.
      }
      if (!ok) break;
    }
    if (!ok || set.empty()) continue;
    // A disabled step that an arrival could enable would act between the others' actions
    // and A_i's, so it must commute with A_i's deliveries. In SUB-FINISH or IDLE it can
    // become an offer (a help held or arriving; busy makes IDLE, where when-help reads the
    // queue) or FINISH (once the last sub-fin arrives), which ignores a help and does not
    // answer is-blocked. Awaiting a reply, a reject resumes a phase whose step reads the
    // help queue (so no help may be delivered in A_i) and, from S- or R-REPLY, a sweep
    // that may end (so no sub-fin: whether i answers busy would change); an accept leads
    // to I-HELPING or HELPING, whose steps read neither; detection reads the waiting a
    // join may start.
    const auto mine = std::lower_bound(s.held.begin(), s.held.end(), HeldHelp{i, 0});
    const bool holds_help = mine != s.held.end() && mine->agent == i;
    if (!step_enabled && finishing_phase &&
        (may.help || holds_help || (may.sub_fin && delivers_read && !delivers_sub_fin)))
      continue;
    if (!step_enabled && may.reply &&
        (delivers_help || may.detection ||
         (delivers_sub_fin && (me.phase == Phase::SReply || me.phase == Phase::RReply))))
      continue;
    if (has_delivery && !inbox_cannot_overflow_[i]) continue;
    for (const Action* a : set) take(*a);
    return true;
  }
  return false;
}

bool ObjectSortingModel::for_each_reduced_successor(const State& s, std::uint32_t reads,
                                                    SuccessorVisitor visit) const {
  if (!reduction_applies(reads)) return false;
  ThreadScratch<SuccessorMemo> memo;  // Reused across calls on this thread.
  if (!stubborn_set(s, reads, *memo)) return false;
  for (const std::size_t k : memo->chosen)
    for (const auto& [a, t] : memo->of(k)) visit(a, t);
  return true;
}

void ObjectSortingModel::reduced_actions(const State& s, std::uint32_t reads,
                                         std::vector<Action>& out) const {
  for_each_reduced_successor(s, reads, [&](const Action& a, const State&) { out.push_back(a); });
}

}  // namespace sortcheck::model
