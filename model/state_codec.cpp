#include "model/state_codec.hpp"

#include <cassert>
#include <string>

namespace sortcheck::model {

namespace {

/// Writes `v` as a LEB128 varint at `p`, into memory sized in advance; returns the end. A
/// free function on a local pointer: the pointer stays in a register.
[[nodiscard]] inline std::uint8_t* put(std::uint8_t* p, std::uint64_t v) {
  while (v >= 0x80) {
    *p++ = static_cast<std::uint8_t>(v | 0x80);
    v >>= 7;
  }
  *p++ = static_cast<std::uint8_t>(v);
  return p;
}

/// Reads LEB128 varints. Checked: each against the end of the bytes and a bound, so that
/// malformed bytes throw MalformedState and never read past the buffer. Unchecked: for the
/// bytes this encoder wrote, which need neither.
template <bool Checked>
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> bytes)
      : begin_(bytes.data()), p_(bytes.data()), end_(bytes.data() + bytes.size()) {}
  std::uint64_t get() {
    std::uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (Checked && p_ == end_) malformed("cut short");
      const std::uint8_t b = *p_++;
      v |= static_cast<std::uint64_t>(b & 0x7F) << shift;
      if ((b & 0x80) == 0) return v;
    }
    malformed("a number of more than 64 bits");
  }
  /// A number below `bound`, as a T.
  template <class T>
  T below(std::uint64_t bound, const char* what) {
    const std::uint64_t v = get();
    check(v < bound, what);
    return static_cast<T>(v);
  }
  /// A cell of the area.
  Cell cell(const World& world) {
    const auto x =
        below<std::int32_t>(static_cast<std::uint64_t>(world.scenario().width), "a cell");
    return {x, below<std::int32_t>(static_cast<std::uint64_t>(world.scenario().height), "a cell")};
  }
  /// Checked: throws unless `ok`.
  void check(bool ok, const char* what) const {
    if (Checked && !ok) malformed(what);
  }
  [[nodiscard]] bool done() const { return p_ == end_; }
  [[noreturn]] void malformed(const char* what) const {
    throw MalformedState("a malformed state encoding (" + std::string(what) + " at byte " +
                         std::to_string(p_ - begin_) + " of " + std::to_string(end_ - begin_) +
                         ")");
  }

 private:
  const std::uint8_t* begin_;
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

[[nodiscard]] bool position_implied(Phase p) { return p == Phase::Searching; }

/// The bytes of `s`, written at `p` (at most `encoding_bound(s)`), in one part per agent
/// (its local state, the helps it holds, the messages to it, the sub-fin it has seen) and a
/// last part for the objects and flags. When `ends` is given, `ends[k]` gets the offset from
/// `p` where part k ends: a store can then keep each part once (docs/model.md "State
/// encoding"). Returns the end. The write pointer and the vectors' bounds are locals: a
/// byte store may alias anything, and would make the compiler load members again.
[[nodiscard]] std::uint8_t* write_world_state(const World& world, const WorldState& s,
                                              std::uint8_t* p, std::uint32_t* ends) {
  std::uint8_t* const base = p;
  const auto words = static_cast<std::size_t>(world.sub_fin_words());
  const HeldHelp* held = s.held.data();
  const HeldHelp* const held_last = held + s.held.size();
  const Envelope* flight = s.in_flight.data();
  const Envelope* const flight_last = flight + s.in_flight.size();
  const std::uint64_t* sub_fin = s.sub_fin.data();
  const std::size_t agents = s.agents.size();
  for (std::size_t a = 0; a < agents; ++a) {
    const AgentState& g = s.agents[a];
    const bool implied =
        position_implied(g.phase) && g.pos == world.sweep(static_cast<AgentId>(a))[g.sweep];
    p = put(p, static_cast<std::uint64_t>(g.phase) << 1 | (implied ? 1 : 0));
    if (!implied) {
      p = put(p, static_cast<std::uint64_t>(g.pos.x));
      p = put(p, static_cast<std::uint64_t>(g.pos.y));
    }
    p = put(p, g.sweep);
    p = put(p, static_cast<std::uint16_t>(g.object + 1));
    p = put(p, g.partners);
    // Rarely set: one flag byte, then only the fields the flags name.
    const bool has_own = g.own != no_object;
    const bool has_detect = g.scheme != SchemeState{};
    const bool has_slack = g.slack != 0;
    const bool has_offered = g.offered != no_object;
    *p++ = static_cast<std::uint8_t>((has_own ? 1u : 0u) | (has_detect ? 2u : 0u) |
                                     (has_slack ? 4u : 0u) | (has_offered ? 8u : 0u) |
                                     (g.left ? 16u : 0u));
    if (has_own) p = put(p, g.own);
    if (has_slack) p = put(p, g.slack);
    if (has_offered) p = put(p, g.offered);
    if (has_detect) {
      p = put(p, g.scheme.waited);
      p = put(p, g.scheme.heard);
      p = put(p, static_cast<std::uint16_t>(g.scheme.best + 1));
      p = put(p, g.scheme.detect);
    }
    // Held helps and messages in flight are sorted by agent: each agent's run is next.
    const HeldHelp* held_end = held;
    while (held_end != held_last && held_end->agent == a) ++held_end;
    p = put(p, static_cast<std::uint64_t>(held_end - held));
    for (; held != held_end; ++held) p = put(p, held->object);
    const Envelope* flight_end = flight;
    while (flight_end != flight_last && flight_end->to == a) ++flight_end;
    p = put(p, static_cast<std::uint64_t>(flight_end - flight));
    for (; flight != flight_end; ++flight) {
      const Envelope& e = *flight;
      p = put(p, e.from);
      static_assert(message_kind_count <= 16, "the kind takes the low 4 bits");
      p = put(p, static_cast<std::uint64_t>(e.age) << 5 | (e.waiting ? 16u : 0u) |
                     static_cast<std::uint64_t>(e.kind));
      p = put(p, static_cast<std::uint16_t>(e.object + 1));
      if (e.kind == MessageKind::WillHelp) {
        p = put(p, static_cast<std::uint64_t>(e.pos.x));
        p = put(p, static_cast<std::uint64_t>(e.pos.y));
      }
    }
    if (words == 1)
      p = put(p, sub_fin[a]);
    else
      for (std::size_t k = 0; k < words; ++k) p = put(p, sub_fin[a * words + k]);
    if (ends != nullptr) ends[a] = static_cast<std::uint32_t>(p - base);
  }
  assert(held == held_last && flight == flight_last);
  for (const ObjectState& o : s.objects) {
    const ObjectState obj = o;
    p = put(p, static_cast<std::uint64_t>(obj.status));
    if (obj.status == ObjectStatus::Carried) {
      p = put(p, static_cast<std::uint64_t>(obj.pos.x));
      p = put(p, static_cast<std::uint64_t>(obj.pos.y));
    }
  }
  const Monitors& mon = s.monitors;
  const bool batches_only = !mon.on() && mon.tracks_batches();
  p = put(p, (s.overflow ? 1 : 0) | (s.protocol_error ? 2 : 0) | (mon.on() ? 4 : 0) |
                 (batches_only ? 8 : 0) | (mon.tracks_happens_before() ? 16 : 0));
  if (batches_only) {
    for (const std::uint16_t v : mon.found_batch) p = put(p, v);
    p = put(p, mon.batches);
  }
  if (mon.on()) {
    for (const std::uint32_t v : mon.waited) p = put(p, v);
    for (const std::uint8_t v : mon.reached) p = put(p, v);
    for (const std::uint16_t v : mon.found_batch) p = put(p, v);
    p = put(p, mon.batches);
    for (std::uint16_t b = 0; b < mon.batches; ++b) {
      p = put(p, mon.w_size[b]);
      p = put(p, mon.w_steady[b]);
    }
  }
  if (mon.tracks_happens_before()) {
    for (const std::uint64_t v : mon.answered_at_find) p = put(p, v);
    p = put(p, mon.answered);
  }
  if (ends != nullptr) ends[agents] = static_cast<std::uint32_t>(p - base);
  return p;
}

/// Every field but the sub-fin words is below 2^35, so at most 5 LEB128 bytes; a 64-bit
/// word takes at most 10.
[[nodiscard]] std::size_t encoding_bound(const WorldState& s) {
  constexpr std::size_t small_field = 5, word_field = 10;
  return small_field * (s.agents.size() * 15 + s.objects.size() * 3 + s.held.size() +
                        s.in_flight.size() * 5 + 6 + 2 * s.monitors.waited.size() +
                        s.monitors.found_batch.size() + 2 * s.monitors.w_size.size()) +
         word_field * (s.sub_fin.size() + s.monitors.answered_at_find.size() + 1);
}

}  // namespace

void encode_world_state(const World& world, const WorldState& s, std::vector<std::uint8_t>& out,
                        std::uint32_t* part_ends) {
  // Usually through a stack buffer: no zero-fill of the whole bound in `out`.
  constexpr std::size_t stack_bytes = 1024;
  const std::size_t bound = encoding_bound(s);
  const std::size_t start = out.size();
  if (bound <= stack_bytes) {
    std::uint8_t buffer[stack_bytes];
    const std::uint8_t* end = write_world_state(world, s, buffer, part_ends);
    assert(static_cast<std::size_t>(end - buffer) <= bound);
    out.insert(out.end(), static_cast<const std::uint8_t*>(buffer), end);
  } else {
    out.resize(start + bound);
    const std::uint8_t* end = write_world_state(world, s, out.data() + start, part_ends);
    assert(static_cast<std::size_t>(end - (out.data() + start)) <= bound);
    out.resize(static_cast<std::size_t>(end - out.data()));
  }
}

namespace {

/// decode_world_state, or with `Checked` false decode_stored_world_state.
template <bool Checked>
void decode(const World& world, std::span<const std::uint8_t> bytes, WorldState& s) {
  Reader<Checked> in(bytes);
  const auto agents = static_cast<std::uint64_t>(world.agent_count());
  const auto objects = static_cast<std::uint64_t>(world.object_count());
  constexpr std::uint64_t u8 = std::uint64_t{1} << 8, u16 = std::uint64_t{1} << 16,
                          u32 = std::uint64_t{1} << 32;
  s.agents.resize(agents);
  const int words = world.sub_fin_words();
  s.sub_fin.resize(static_cast<std::size_t>(world.agent_count() * words));
  s.held.clear();
  s.in_flight.clear();
  for (std::size_t a = 0; a < s.agents.size(); ++a) {
    AgentState& g = s.agents[a];
    const auto& sweep = world.sweep(static_cast<AgentId>(a));
    const auto head = in.template below<std::uint64_t>(2 * phase_count, "a phase");
    g.phase = static_cast<Phase>(head >> 1);
    const bool implied = (head & 1) != 0;
    if (!implied) g.pos = in.cell(world);
    g.sweep = in.template below<std::uint32_t>(sweep.size(), "a sweep index");
    if (implied) g.pos = sweep[g.sweep];
    g.object =
        static_cast<ObjectId>(in.template below<std::uint16_t>(objects + 1, "an object") - 1);
    g.partners = in.template below<std::uint16_t>(agents + 1, "a partner count");
    const auto extras = in.template below<std::uint64_t>(32, "an agent's flags");
    g.left = (extras & 16) != 0;
    g.own = (extras & 1) != 0 ? in.template below<ObjectId>(objects, "an object") : no_object;
    g.slack = (extras & 4) != 0 ? in.template below<std::uint8_t>(u8, "a slack") : 0;
    g.offered = (extras & 8) != 0 ? in.template below<ObjectId>(objects, "an object") : no_object;
    if ((extras & 2) != 0) {
      g.scheme.waited = in.template below<std::uint32_t>(u32, "a wait");
      g.scheme.heard = in.template below<std::uint16_t>(u16, "a count of blocked messages");
      g.scheme.best =
          static_cast<ObjectId>(in.template below<std::uint16_t>(objects + 1, "an object") - 1);
      g.scheme.detect = in.template below<std::uint8_t>(8, "detection flags");
    } else {
      g.scheme = {};
    }
    // Held helps and messages in flight: sorted, as WorldState keeps them.
    for (std::uint64_t n = in.get(); n > 0; --n) {
      const HeldHelp h{.agent = static_cast<AgentId>(a),
                       .object = in.template below<ObjectId>(objects, "a held help")};
      in.check(s.held.empty() || s.held.back() < h, "held helps out of order");
      s.held.push_back(h);
    }
    const std::size_t first_message = s.in_flight.size();
    for (std::uint64_t n = in.get(); n > 0; --n) {
      Envelope& e = s.in_flight.emplace_back();
      e.to = static_cast<AgentId>(a);
      e.from = in.template below<AgentId>(agents, "a sender");
      in.check(s.in_flight.size() <= first_message + 1 || e.from >= s.in_flight.end()[-2].from,
               "messages out of order");
      const auto kind_age = in.template below<std::uint64_t>(u8 << 5, "a message's kind and age");
      in.check((kind_age & 15) < message_kind_count, "a message kind");
      e.kind = static_cast<MessageKind>(kind_age & 15);
      e.waiting = (kind_age & 16) != 0;
      e.age = static_cast<std::uint8_t>(kind_age >> 5);
      e.object =
          static_cast<ObjectId>(in.template below<std::uint16_t>(objects + 1, "an object") - 1);
      if (e.kind == MessageKind::WillHelp) e.pos = in.cell(world);
    }
    for (int k = 0; k < words; ++k) s.sub_fin[a * words + k] = in.get();
  }
  if (const auto rest = agents % 64; Checked && rest != 0)  // No bit for an agent past the last.
    for (std::size_t a = 0; a < s.agents.size(); ++a)
      in.check((s.sub_fin[a * words + words - 1] >> rest) == 0, "a sub-fin bit");
  s.objects.resize(objects);
  for (std::size_t o = 0; o < s.objects.size(); ++o) {
    ObjectState& obj = s.objects[o];
    obj.status = in.template below<ObjectStatus>(4, "an object status");
    const ObjectSpec& spec = world.object(static_cast<ObjectId>(o));
    if (obj.status == ObjectStatus::Carried)
      obj.pos = in.cell(world);
    else
      obj.pos = obj.status == ObjectStatus::Delivered ? spec.to : spec.at;
  }
  const auto flags = in.template below<std::uint64_t>(32, "the state's flags");
  in.check((flags & 12) != 12, "the state's flags");
  in.check((flags & 16) == 0 || ((flags & 4) != 0 && objects <= max_happens_before_objects),
           "the state's flags");
  s.overflow = (flags & 1) != 0;
  s.protocol_error = (flags & 2) != 0;
  Monitors& mon = s.monitors;
  if ((flags & 8) != 0) {
    mon = {};
    mon.found_batch.resize(objects);
    for (std::uint16_t& v : mon.found_batch) v = in.template below<std::uint16_t>(u16, "a batch");
    mon.batches = in.template below<std::uint16_t>(u16, "a batch count");
  } else if ((flags & 4) != 0) {
    mon.waited.resize(agents);
    for (std::uint32_t& v : mon.waited) v = in.template below<std::uint32_t>(u32, "a wait");
    mon.reached.resize(mon.waited.size());
    for (std::uint8_t& v : mon.reached) v = in.template below<std::uint8_t>(2, "a reached flag");
    mon.found_batch.resize(objects);
    for (std::uint16_t& v : mon.found_batch) v = in.template below<std::uint16_t>(u16, "a batch");
    mon.batches = in.template below<std::uint16_t>(u16, "a batch count");
    mon.w_size.resize(mon.batches);
    mon.w_steady.resize(mon.batches);
    for (std::uint16_t b = 0; b < mon.batches; ++b) {
      mon.w_size[b] = in.template below<std::uint16_t>(u16, "a batch size");
      mon.w_steady[b] = in.template below<std::uint32_t>(u32, "a batch's steady count");
    }
  } else {
    mon = {};
  }
  if ((flags & 16) != 0) {
    const std::uint64_t all = objects == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << objects) - 1;
    mon.answered_at_find.resize(objects);
    for (std::uint64_t& v : mon.answered_at_find) {
      v = in.get();
      in.check((v & ~all) == 0, "an object set");
    }
    mon.answered = in.get();
    in.check((mon.answered & ~all) == 0, "an object set");
  }
  in.check(in.done(), "bytes past the state");
}

}  // namespace

void decode_world_state(const World& world, std::span<const std::uint8_t> bytes, WorldState& s) {
  decode<true>(world, bytes, s);
}

void decode_stored_world_state(const World& world, std::span<const std::uint8_t> bytes,
                               WorldState& s) {
  decode<false>(world, bytes, s);
}

}  // namespace sortcheck::model
