#include "model/object_sorting_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <stdexcept>

#include "model/engine.hpp"
#include "model/state_codec.hpp"
#include "model/thread_scratch.hpp"

namespace sortcheck::model {

namespace {

/// Enumerates every resolution of the choices inside one action, depth first: run, read
/// the choices taken, advance the last one that has an untried option, run again.
class OdometerChooser final : public Chooser {
 public:
  std::size_t choose(std::size_t n) override {
    const std::uint16_t v = pos_ < prefix_.size() ? prefix_[pos_] : std::uint16_t{0};
    taken_.push_back({v, n});
    ++pos_;
    return v;
  }
  [[nodiscard]] bool chose() const { return !taken_.empty(); }
  [[nodiscard]] std::vector<std::uint16_t> choices() const {
    std::vector<std::uint16_t> out;
    for (const auto& [v, n] : taken_) out.push_back(v);
    return out;
  }
  bool advance() {
    for (std::size_t i = taken_.size(); i-- > 0;) {
      if (taken_[i].first + 1u < taken_[i].second) {
        prefix_ = choices();
        prefix_.resize(i + 1);
        ++prefix_[i];
        taken_.clear();
        pos_ = 0;
        return true;
      }
    }
    return false;
  }

 private:
  std::vector<std::uint16_t> prefix_;
  std::vector<std::pair<std::uint16_t, std::size_t>> taken_;
  std::size_t pos_ = 0;
};

/// Resolves choices from a recorded action.
class ReplayChooser final : public Chooser {
 public:
  explicit ReplayChooser(const std::vector<std::uint16_t>& choices) : choices_(choices) {}
  std::size_t choose(std::size_t n) override {
    if (pos_ >= choices_.size() || choices_[pos_] >= n)
      throw std::invalid_argument("action's choices do not fit this state");
    return choices_[pos_++];
  }
  /// Every recorded choice was asked for.
  [[nodiscard]] bool consumed() const { return pos_ == choices_.size(); }

 private:
  const std::vector<std::uint16_t>& choices_;
  std::size_t pos_ = 0;
};

/// Draws each choice uniformly and records it, so the action replays.
class RandomChooser final : public Chooser {
 public:
  RandomChooser(checker::Random& rng, std::vector<std::uint16_t>& taken)
      : rng_(rng), taken_(taken) {}
  std::size_t choose(std::size_t n) override {
    const auto v = static_cast<std::uint16_t>(rng_.below(n));
    taken_.push_back(v);
    return v;
  }

 private:
  checker::Random& rng_;
  std::vector<std::uint16_t>& taken_;
};

}  // namespace

ObjectSortingModel::ObjectSortingModel(World world, StrategyTable strategies, ModelOptions options)
    : world_(std::move(world)), strategies_(strategies), options_(options) {
  if (options_.latency < 1 || options_.latency > 255)
    throw std::invalid_argument("latency must be between 1 and 255");
  const Readings& r = options_.readings;
  if (options_.semantics == Semantics::Async && r.travel_slack > 0)
    throw std::invalid_argument(
        "variant travel-slack applies to --semantics sync: async already lets any agent's step "
        "wait behind any other action");
  if (options_.semantics == Semantics::Async && r.module_order != ModuleOrder::CommunicationFirst)
    throw std::invalid_argument(
        "variant module-order applies to --semantics sync: async has no time units to order");
  if (options_.semantics == Semantics::Async && r.feasible_l == FeasibleL::FoundTogether)
    throw std::invalid_argument(
        "variant feasible-l=found-together applies to --semantics sync: without a common clock "
        "\"found at the same time\" has no meaning");
  if (r.sorted_sequence == SortedSequence::Kept && r.feasible_l != FeasibleL::FoundTogether)
    throw std::invalid_argument(
        "variant sorted-sequence=kept keeps the sequence of L_t: it needs "
        "feasible-l=found-together");
  if (options_.semantics == Semantics::Sync && r.delivery != Delivery::One)
    throw std::invalid_argument(
        "variant delivery applies to --semantics async: a sync time unit already delivers "
        "every message due to an agent together");
  if (r.timer != Timer::Counted && (options_.semantics == Semantics::Sync || options_.monitors))
    throw std::invalid_argument(
        "variant timer=any-step applies to --semantics async without the timed claims: a sync "
        "time unit is a real unit, and theorem1 and lemma1 read the wait clock");
  if (options_.semantics == Semantics::Sync && r.detection == DetectionMode::Ideal)
    throw std::invalid_argument(
        "variant detection=ideal applies to --semantics async: under sync the timeout of "
        "Theorem 1 is exact, and a time unit has no single moment to judge the oracle at");
  if (r.travel_slack > max_travel_slack)
    throw std::invalid_argument(
        fmt::format("variant travel-slack must be at most {}", max_travel_slack));
  partners_within_slots_ = partners_within_slots(strategies_);
  inbox_cannot_overflow_ = inboxes_that_cannot_overflow(world_, strategies_);
}

ObjectSortingModel ObjectSortingModel::starting_at(State s) const {
  ObjectSortingModel m = *this;
  m.start_ = std::move(s);
  return m;
}

void ObjectSortingModel::init_states(std::vector<State>& out) const {
  if (start_) {
    out.push_back(*start_);
    return;
  }
  State s;
  for (int a = 0; a < world_.agent_count(); ++a)
    s.agents.push_back(
        {.phase = Phase::Searching, .pos = world_.sweep(static_cast<AgentId>(a))[0]});
  for (int o = 0; o < world_.object_count(); ++o)
    s.objects.push_back(
        {.status = ObjectStatus::Unfound, .pos = world_.object(static_cast<ObjectId>(o)).at});
  s.sub_fin.assign(static_cast<std::size_t>(world_.agent_count() * world_.sub_fin_words()), 0);
  if (options_.monitors) {
    s.monitors.waited.assign(s.agents.size(), 0);
    s.monitors.reached.assign(s.agents.size(), 0);
    if (options_.semantics == Semantics::Async && s.objects.size() <= max_happens_before_objects)
      s.monitors.answered_at_find.assign(s.objects.size(), 0);
  }
  // Which time unit found each object: for the timed claims, and for the reading of L_t.
  if (options_.monitors || options_.readings.feasible_l == FeasibleL::FoundTogether)
    s.monitors.found_batch.assign(s.objects.size(), 0);
  out.push_back(std::move(s));
}

bool ObjectSortingModel::is_valid_end(const State& s) const {
  return std::all_of(s.agents.begin(), s.agents.end(),
                     [](const AgentState& a) { return a.phase == Phase::Finish; });
}

void ObjectSortingModel::candidates(const State& s, std::vector<Action>& out) const {
  // A channel overflowed or a message had no transition: the run ends in a violation that
  // is always checked (properties/catalogue.cpp), so this end is never silent.
  if (s.overflow || s.protocol_error) return;
  if (options_.semantics == Semantics::Sync) {
    out.push_back({.kind = ActionKind::Tick});
    return;
  }
  const bool inbox = options_.readings.delivery == Delivery::Inbox;
  for (std::size_t i = 0; i < s.in_flight.size(); ++i) {
    const Envelope& e = s.in_flight[i];
    const bool new_receiver = i == 0 || s.in_flight[i - 1].to != e.to;
    if (inbox ? new_receiver : new_receiver || s.in_flight[i - 1].from != e.from)
      out.push_back(inbox ? Action{.kind = ActionKind::Receive, .agent = e.to}
                          : Action{.kind = ActionKind::Deliver, .agent = e.to, .peer = e.from});
  }
  for (int a = 0; a < world_.agent_count(); ++a)
    out.push_back({.kind = ActionKind::Step, .agent = static_cast<std::uint16_t>(a)});
  for (int o = 0; o < world_.object_count(); ++o)
    if (s.objects[o].status == ObjectStatus::Carried)
      out.push_back({.kind = ActionKind::Carry, .agent = static_cast<std::uint16_t>(o)});
}

void ObjectSortingModel::for_each_successor(const State& s, SuccessorVisitor visit) const {
  // Reused across calls on this thread, so an expansion allocates nothing.
  ThreadScratch<std::vector<Action>> base;
  base->clear();
  candidates(s, *base);
  for (const Action& a : *base) expand(s, a, visit);
}

void ObjectSortingModel::expand(const State& s, const Action& a, SuccessorVisitor visit) const {
  if (a.kind == ActionKind::Step &&
      !Engine::may_step(world_, strategies_, options_.readings, s, a.agent)) {
#ifndef NDEBUG
    OdometerChooser probe_chooser;
    State probe = s;
    assert(!apply(probe, a, probe_chooser, nullptr) && "may_step filtered a real step");
#endif
    return;
  }
  ThreadScratch<State> scratch;  // Reused across calls on this thread.
  State& next = *scratch;
  OdometerChooser chooser;
  do {
    copy_state(next, s);                           // Reuses the scratch state's storage.
    if (!apply(next, a, chooser, nullptr)) break;  // A no-op step is no action.
    if (!chooser.chose()) {
      visit(a, next);
    } else {
      Action resolved = a;
      resolved.choices = chooser.choices();
      visit(resolved, next);
    }
  } while (chooser.advance());
}

void ObjectSortingModel::successors(const State& s,
                                    std::vector<std::pair<Action, State>>& out) const {
  for_each_successor(s, [&](const Action& a, const State& next) { out.emplace_back(a, next); });
}

void ObjectSortingModel::actions(const State& s, std::vector<Action>& out) const {
  for_each_successor(s, [&](const Action& a, const State&) { out.push_back(a); });
}

ObjectSortingModel::State ObjectSortingModel::next_state(const State& s, const Action& a) const {
  State next = s;
  ReplayChooser chooser(a.choices);
  apply(next, a, chooser, nullptr);
  return next;
}

ObjectSortingModel::State ObjectSortingModel::next_state_logged(const State& s, const Action& a,
                                                                StepLog& log) const {
  log.agents.assign(static_cast<std::size_t>(world_.agent_count()), {});
  log.events.clear();
  State next = s;
  ReplayChooser chooser(a.choices);
  apply(next, a, chooser, &log);
  return next;
}

std::optional<ObjectSortingModel::State> ObjectSortingModel::legal_successor(
    const State& s, const Action& a) const {
  ThreadScratch<std::vector<Action>> base;
  base->clear();
  candidates(s, *base);
  Action bare = a;
  bare.choices.clear();
  if (std::find(base->begin(), base->end(), bare) == base->end()) return std::nullopt;
  // `actions(s)` lists every resolution of the choices, each choice within its range, and
  // no no-op step: exactly the choice lists a strict replay accepts.
  State next = s;
  ReplayChooser chooser(a.choices);
  try {
    if (!apply(next, a, chooser, nullptr) || !chooser.consumed()) return std::nullopt;
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
  return next;
}

bool ObjectSortingModel::random_step(State& s, checker::Random& rng, Action& taken,
                                     MessageTally* tally) const {
  ThreadScratch<std::vector<Action>> base;
  base->clear();
  candidates(s, *base);
  std::vector<Action>& untried = *base;
  ThreadScratch<State> backup;
  MessageTally sent{};
  while (!untried.empty()) {
    // Uniform over the enabled actions: draw among the untried, drop the no-ops.
    const std::size_t k = untried.size() > 1 ? rng.below(untried.size()) : 0;
    taken = untried[k];
    untried[k] = untried.back();
    untried.pop_back();
    if (taken.kind == ActionKind::Step &&
        !Engine::may_step(world_, strategies_, options_.readings, s, taken.agent))
      continue;
    const bool may_be_noop = taken.kind == ActionKind::Step || taken.kind == ActionKind::Carry;
    if (may_be_noop) *backup = s;
    RandomChooser chooser(rng, taken.choices);
    sent.fill(0);
    if (apply(s, taken, chooser, nullptr, &sent)) {
      if (tally != nullptr)
        for (std::size_t i = 0; i < sent.size(); ++i) (*tally)[i] += sent[i];
      return true;
    }
    s = *backup;  // A no-op is no action; only Step and Carry can be one.
  }
  return false;
}

bool ObjectSortingModel::apply(State& s, const Action& a, Chooser& chooser, StepLog* log,
                               MessageTally* tally) const {
  std::fill(s.monitors.reached.begin(), s.monitors.reached.end(), 0);  // Of the last action only.
  Engine engine(world_, strategies_, s, chooser, log, options_.readings);
  engine.count_sends(tally);
  switch (a.kind) {
    case ActionKind::Tick: tick(s, chooser, log, tally); return true;
    case ActionKind::Deliver:
    case ActionKind::Receive: deliver(s, a, chooser, log, tally); return true;
    case ActionKind::Step: return engine.step(a.agent);
    case ActionKind::Carry: return engine.carry(a.agent);
  }
  return false;
}

namespace {

/// The communication module on `due`, sorted by receiver and FIFO per pair: each receiver
/// handles its messages in order, and its will-helps together by one select-partner.
void communicate(Engine& engine, std::span<const Envelope> due) {
  ThreadScratch<std::vector<Envelope>> offers;
  for (std::size_t i = 0; i < due.size();) {
    std::size_t j = i;
    offers->clear();
    for (; j < due.size() && due[j].to == due[i].to; ++j) {
      if (due[j].kind == MessageKind::WillHelp)
        offers->push_back(due[j]);
      else
        engine.receive(due[j]);
    }
    if (!offers->empty()) engine.receive_offers(due[i].to, *offers);
    i = j;
  }
}

}  // namespace

void ObjectSortingModel::deliver(State& s, const Action& a, Chooser& chooser, StepLog* log,
                                 MessageTally* tally) const {
  Engine engine(world_, strategies_, s, chooser, log, options_.readings);
  engine.count_sends(tally);
  if (a.kind == ActionKind::Receive) {
    // `delivery=inbox`: every message to the agent, in (from, send) order. What it sends
    // goes to others, so the range taken out is the whole of its inbox.
    const auto [first, last] =
        std::equal_range(s.in_flight.begin(), s.in_flight.end(), Envelope{.to = a.agent},
                         [](const Envelope& x, const Envelope& y) { return x.to < y.to; });
    assert(first != last);
    ThreadScratch<std::vector<Envelope>> due;
    due->assign(first, last);
    s.in_flight.erase(first, last);
    communicate(engine, *due);
    return;
  }
  const auto it = std::find_if(s.in_flight.begin(), s.in_flight.end(), [&](const Envelope& e) {
    return e.to == a.agent && e.from == a.peer;
  });
  assert(it != s.in_flight.end());
  const Envelope e = *it;
  s.in_flight.erase(it);
  if (e.kind == MessageKind::WillHelp)
    engine.receive_offers(e.to, {&e, 1});
  else
    engine.receive(e);
}

void ObjectSortingModel::tick(State& s, Chooser& chooser, StepLog* log, MessageTally* tally) const {
  // 1. Deliveries: a message may arrive once it has been in flight for one unit and must
  // by `latency` units; one held back holds back the later ones of its pair (FIFO).
  std::vector<Envelope> due, later;
  for (std::size_t i = 0; i < s.in_flight.size(); ++i) {
    Envelope e = s.in_flight[i];
    const bool same_pair =
        i > 0 && s.in_flight[i - 1].to == e.to && s.in_flight[i - 1].from == e.from;
    const bool blocked =
        same_pair && !later.empty() && later.back().to == e.to && later.back().from == e.from;
    const bool forced = e.age + 1 >= options_.latency;
    if (!blocked && (forced || chooser.choose(2) == 0)) {
      due.push_back(e);
    } else {
      ++e.age;
      later.push_back(e);
    }
  }
  s.in_flight = std::move(later);
  Engine engine(world_, strategies_, s, chooser, log, options_.readings);
  engine.count_sends(tally);
  engine.buffer_sends(true);  // What is sent in this unit arrives in a later one.
  // `module-order` (Lin & Hsu §5 lists "search, motion and communication"): by default the
  // unit's deliveries come first, so an agent acts on a message in the unit it arrives.
  const bool communication_first =
      options_.readings.module_order == ModuleOrder::CommunicationFirst;
  // Groups complete at the start of the unit carry in it; one that completes during the
  // unit's communication (`leave=when-accepted`: a reject releases it) waits for the next.
  std::vector<bool> carrying(s.objects.size());
  for (std::size_t o = 0; o < s.objects.size(); ++o)
    carrying[o] = s.objects[o].status == ObjectStatus::Carried;
  if (communication_first) communicate(engine, due);
  // 2. Groups that are complete carry their objects one cell.
  std::vector<bool> acted(s.agents.size(), false);
  for (int o = 0; o < world_.object_count(); ++o) {
    if (!carrying[o]) continue;
    for (std::size_t a = 0; a < s.agents.size(); ++a)
      if (is_moving(s.agents[a].phase) && s.agents[a].object == o) acted[a] = true;
    engine.carry(static_cast<ObjectId>(o));
  }
  // 3. Every other agent takes its time unit, in id order; their effects do not depend on
  // the order (docs/model.md "Sync semantics").
  for (std::size_t a = 0; a < s.agents.size(); ++a)
    if (!acted[a]) engine.step(static_cast<AgentId>(a));
  if (!communication_first) communicate(engine, due);
  engine.flush_outbox();
  if (s.monitors.tracks_batches()) update_monitors(s);
}

void ObjectSortingModel::update_monitors(State& s) const {
  Monitors& mon = s.monitors;
  if (std::find(mon.found_batch.begin(), mon.found_batch.end(), mon.batches + 1) !=
      mon.found_batch.end()) {
    ++mon.batches;  // Large objects were found in this unit: they share its batch, L_t.
    if (mon.on()) {
      mon.w_size.push_back(0);
      mon.w_steady.push_back(0);
    }
  }
  if (!mon.on()) return;
  // W_{t,u} (Lin & Hsu §4.1): the objects of L_t that some agent waits at.
  std::vector<std::uint16_t> w(mon.batches, 0);
  std::vector<bool> waited_on(s.objects.size(), false);
  for (const AgentState& a : s.agents)
    if (is_waiting(a.phase)) waited_on[a.object] = true;
  for (std::size_t o = 0; o < s.objects.size(); ++o)
    if (waited_on[o]) ++w[mon.found_batch[o] - 1];
  const auto cap = static_cast<std::uint32_t>(
      2 * world_.mtt());  // Lemma 1's 2MTT: beyond it no verdict changes.
  for (std::size_t b = 0; b < w.size(); ++b) {
    if (w[b] == 0 || mon.w_size[b] == 0 || w[b] < mon.w_size[b])
      mon.w_steady[b] = 0;  // Empty, just become non-empty, or fell: the count starts again.
    else if (mon.w_steady[b] < cap)
      ++mon.w_steady[b];
    mon.w_size[b] = w[b];
  }
}

void ObjectSortingModel::encode(const State& s, std::vector<std::uint8_t>& out) const {
  encode_world_state(world_, s, out);
}

void ObjectSortingModel::encode_parts(const State& s, std::vector<std::uint8_t>& out,
                                      std::span<std::uint32_t> part_ends) const {
  assert(part_ends.size() == part_count());
  encode_world_state(world_, s, out, part_ends.data());
}

ObjectSortingModel::State ObjectSortingModel::decode(std::span<const std::uint8_t> bytes) const {
  State s;
  decode_world_state(world_, bytes, s);
  return s;
}

void ObjectSortingModel::decode_into(std::span<const std::uint8_t> bytes, State& s) const {
  decode_world_state(world_, bytes, s);
}

void ObjectSortingModel::decode_stored(std::span<const std::uint8_t> bytes, State& s) const {
  decode_stored_world_state(world_, bytes, s);
#ifndef NDEBUG
  State checked;
  decode_world_state(world_, bytes, checked);
  assert(checked == s && "decode_stored differs from the checked decode");
#endif
}

}  // namespace sortcheck::model
