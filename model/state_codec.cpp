#include "model/state_codec.hpp"

#include <cassert>
#include <string>

namespace sortcheck::model {

namespace {

/// Writes LEB128 varints to memory sized in advance, without per-byte checks.
class Writer {
 public:
  Writer(std::uint8_t* p, std::size_t max_bytes) : p_(p), end_(p + max_bytes) {}
  void put(std::uint64_t v) {
    assert(end_ - p_ >= 10 || (v >> (7 * (end_ - p_))) == 0);  // Within the bound.
    while (v >= 0x80) {
      *p_++ = static_cast<std::uint8_t>(v | 0x80);
      v >>= 7;
    }
    *p_++ = static_cast<std::uint8_t>(v);
  }
  [[nodiscard]] std::uint8_t* pos() const { return p_; }

 private:
  std::uint8_t* p_;
  [[maybe_unused]] std::uint8_t* end_;  // Read by the assert only.
};

/// Reads LEB128 varints, each checked against the end of the bytes and a bound: malformed
/// bytes throw MalformedState, never read past the buffer.
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  std::uint64_t get() {
    std::uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (pos_ == bytes_.size()) malformed("cut short");
      const std::uint8_t b = bytes_[pos_++];
      v |= static_cast<std::uint64_t>(b & 0x7F) << shift;
      if ((b & 0x80) == 0) return v;
    }
    malformed("a number of more than 64 bits");
  }
  /// A number below `bound`, as a T.
  template <class T>
  T below(std::uint64_t bound, const char* what) {
    const std::uint64_t v = get();
    if (v >= bound) malformed(what);
    return static_cast<T>(v);
  }
  /// A cell of the area.
  Cell cell(const World& world) {
    const auto x =
        below<std::int32_t>(static_cast<std::uint64_t>(world.scenario().width), "a cell");
    return {x, below<std::int32_t>(static_cast<std::uint64_t>(world.scenario().height), "a cell")};
  }
  [[nodiscard]] bool done() const { return pos_ == bytes_.size(); }
  [[noreturn]] void malformed(const char* what) const {
    throw MalformedState("a malformed state encoding (" + std::string(what) + " at byte " +
                         std::to_string(pos_) + " of " + std::to_string(bytes_.size()) + ")");
  }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
};

[[nodiscard]] bool position_implied(Phase p) { return p == Phase::Searching; }

/// The bytes of `s`, written to `w` (at most `encoding_bound(s)`), in one part per agent
/// (its local state, the helps it holds, the messages to it, the sub-fin it has seen) and a
/// last part for the objects and flags. When `ends` is given, `ends[k]` gets the offset from
/// `base` where part k ends: a store can then keep each part once (docs/model.md "State
/// encoding").
void write_world_state(const World& world, const WorldState& s, Writer& w, std::uint32_t* ends,
                       const std::uint8_t* base) {
  const int words = world.sub_fin_words();
  std::size_t held = 0, flight = 0;
  for (std::size_t a = 0; a < s.agents.size(); ++a) {
    const AgentState& g = s.agents[a];
    const bool implied =
        position_implied(g.phase) && g.pos == world.sweep(static_cast<AgentId>(a))[g.sweep];
    w.put(static_cast<std::uint64_t>(g.phase) << 1 | (implied ? 1 : 0));
    if (!implied) {
      w.put(static_cast<std::uint64_t>(g.pos.x));
      w.put(static_cast<std::uint64_t>(g.pos.y));
    }
    w.put(g.sweep);
    w.put(static_cast<std::uint16_t>(g.object + 1));
    w.put(g.partners);
    // Rarely set: one flag byte, then only the fields the flags name.
    const bool has_own = g.own != no_object;
    const bool has_detect = g.waited != 0 || g.heard != 0 || g.best != no_object || g.detect != 0;
    const bool has_slack = g.slack != 0;
    const bool has_offered = g.offered != no_object;
    w.put((has_own ? 1u : 0u) | (has_detect ? 2u : 0u) | (has_slack ? 4u : 0u) |
          (has_offered ? 8u : 0u));
    if (has_own) w.put(g.own);
    if (has_slack) w.put(g.slack);
    if (has_offered) w.put(g.offered);
    if (has_detect) {
      w.put(g.waited);
      w.put(g.heard);
      w.put(static_cast<std::uint16_t>(g.best + 1));
      w.put(g.detect);
    }
    // Held helps and messages in flight are sorted by agent: each agent's run is next.
    std::size_t held_end = held;
    while (held_end < s.held.size() && s.held[held_end].agent == a) ++held_end;
    w.put(held_end - held);
    for (; held < held_end; ++held) w.put(s.held[held].object);
    std::size_t flight_end = flight;
    while (flight_end < s.in_flight.size() && s.in_flight[flight_end].to == a) ++flight_end;
    w.put(flight_end - flight);
    for (; flight < flight_end; ++flight) {
      const Envelope& e = s.in_flight[flight];
      w.put(e.from);
      static_assert(message_kind_count <= 16, "the kind takes the low 4 bits");
      w.put(static_cast<std::uint64_t>(e.age) << 5 | (e.waiting ? 16u : 0u) |
            static_cast<std::uint64_t>(e.kind));
      w.put(static_cast<std::uint16_t>(e.object + 1));
      if (e.kind == MessageKind::WillHelp) {
        w.put(static_cast<std::uint64_t>(e.pos.x));
        w.put(static_cast<std::uint64_t>(e.pos.y));
      }
    }
    for (int k = 0; k < words; ++k) w.put(s.sub_fin[a * words + k]);
    if (ends != nullptr) ends[a] = static_cast<std::uint32_t>(w.pos() - base);
  }
  assert(held == s.held.size() && flight == s.in_flight.size());
  for (const ObjectState& o : s.objects) {
    w.put(static_cast<std::uint64_t>(o.status));
    if (o.status == ObjectStatus::Carried) {
      w.put(static_cast<std::uint64_t>(o.pos.x));
      w.put(static_cast<std::uint64_t>(o.pos.y));
    }
  }
  const Monitors& mon = s.monitors;
  const bool batches_only = !mon.on() && mon.tracks_batches();
  w.put((s.overflow ? 1 : 0) | (s.protocol_error ? 2 : 0) | (mon.on() ? 4 : 0) |
        (batches_only ? 8 : 0));
  if (batches_only) {
    for (const std::uint16_t v : mon.found_batch) w.put(v);
    w.put(mon.batches);
  }
  if (mon.on()) {
    for (const std::uint32_t v : mon.waited) w.put(v);
    for (const std::uint8_t v : mon.reached) w.put(v);
    for (const std::uint16_t v : mon.found_batch) w.put(v);
    w.put(mon.batches);
    for (std::uint16_t b = 0; b < mon.batches; ++b) {
      w.put(mon.w_size[b]);
      w.put(mon.w_steady[b]);
    }
  }
  if (ends != nullptr) ends[s.agents.size()] = static_cast<std::uint32_t>(w.pos() - base);
}

/// Every field but the sub-fin words is below 2^35, so at most 5 LEB128 bytes; a 64-bit
/// word takes at most 10.
[[nodiscard]] std::size_t encoding_bound(const WorldState& s) {
  constexpr std::size_t small_field = 5, word_field = 10;
  return small_field * (s.agents.size() * 15 + s.objects.size() * 3 + s.held.size() +
                        s.in_flight.size() * 5 + 6 + 2 * s.monitors.waited.size() +
                        s.monitors.found_batch.size() + 2 * s.monitors.w_size.size()) +
         word_field * s.sub_fin.size();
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
    Writer w(buffer, bound);
    write_world_state(world, s, w, part_ends, buffer);
    out.insert(out.end(), buffer, w.pos());
  } else {
    out.resize(start + bound);
    Writer w(out.data() + start, bound);
    write_world_state(world, s, w, part_ends, out.data() + start);
    out.resize(static_cast<std::size_t>(w.pos() - out.data()));
  }
}

void decode_world_state(const World& world, std::span<const std::uint8_t> bytes, WorldState& s) {
  Reader in(bytes);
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
    const auto head = in.below<std::uint64_t>(2 * phase_count, "a phase");
    g.phase = static_cast<Phase>(head >> 1);
    const bool implied = (head & 1) != 0;
    if (!implied) g.pos = in.cell(world);
    g.sweep = in.below<std::uint32_t>(sweep.size(), "a sweep index");
    if (implied) g.pos = sweep[g.sweep];
    g.object = static_cast<ObjectId>(in.below<std::uint16_t>(objects + 1, "an object") - 1);
    g.partners = in.below<std::uint16_t>(agents + 1, "a partner count");
    const auto extras = in.below<std::uint64_t>(16, "an agent's flags");
    g.own = (extras & 1) != 0 ? in.below<ObjectId>(objects, "an object") : no_object;
    g.slack = (extras & 4) != 0 ? in.below<std::uint8_t>(u8, "a slack") : 0;
    g.offered = (extras & 8) != 0 ? in.below<ObjectId>(objects, "an object") : no_object;
    if ((extras & 2) != 0) {
      g.waited = in.below<std::uint32_t>(u32, "a wait");
      g.heard = in.below<std::uint16_t>(u16, "a count of blocked messages");
      g.best = static_cast<ObjectId>(in.below<std::uint16_t>(objects + 1, "an object") - 1);
      g.detect = in.below<std::uint8_t>(8, "detection flags");
    } else {
      g.waited = g.heard = 0;
      g.best = no_object;
      g.detect = 0;
    }
    // Held helps and messages in flight: sorted, as WorldState keeps them.
    for (std::uint64_t n = in.get(); n > 0; --n) {
      const HeldHelp h{.agent = static_cast<AgentId>(a),
                       .object = in.below<ObjectId>(objects, "a held help")};
      if (!s.held.empty() && !(s.held.back() < h)) in.malformed("held helps out of order");
      s.held.push_back(h);
    }
    const std::size_t first_message = s.in_flight.size();
    for (std::uint64_t n = in.get(); n > 0; --n) {
      Envelope& e = s.in_flight.emplace_back();
      e.to = static_cast<AgentId>(a);
      e.from = in.below<AgentId>(agents, "a sender");
      if (s.in_flight.size() > first_message + 1 && e.from < s.in_flight.end()[-2].from)
        in.malformed("messages out of order");
      const auto kind_age = in.below<std::uint64_t>(u8 << 5, "a message's kind and age");
      if ((kind_age & 15) >= message_kind_count) in.malformed("a message kind");
      e.kind = static_cast<MessageKind>(kind_age & 15);
      e.waiting = (kind_age & 16) != 0;
      e.age = static_cast<std::uint8_t>(kind_age >> 5);
      e.object = static_cast<ObjectId>(in.below<std::uint16_t>(objects + 1, "an object") - 1);
      if (e.kind == MessageKind::WillHelp) e.pos = in.cell(world);
    }
    for (int k = 0; k < words; ++k) s.sub_fin[a * words + k] = in.get();
  }
  if (const auto rest = agents % 64; rest != 0)  // No agent past the last: no bit for it.
    for (std::size_t a = 0; a < s.agents.size(); ++a)
      if ((s.sub_fin[a * words + words - 1] >> rest) != 0) in.malformed("a sub-fin bit");
  s.objects.resize(objects);
  for (std::size_t o = 0; o < s.objects.size(); ++o) {
    ObjectState& obj = s.objects[o];
    obj.status = in.below<ObjectStatus>(4, "an object status");
    const ObjectSpec& spec = world.object(static_cast<ObjectId>(o));
    if (obj.status == ObjectStatus::Carried)
      obj.pos = in.cell(world);
    else
      obj.pos = obj.status == ObjectStatus::Delivered ? spec.to : spec.at;
  }
  const auto flags = in.below<std::uint64_t>(16, "the state's flags");
  if ((flags & 12) == 12) in.malformed("the state's flags");
  s.overflow = (flags & 1) != 0;
  s.protocol_error = (flags & 2) != 0;
  Monitors& mon = s.monitors;
  if ((flags & 8) != 0) {
    mon = {};
    mon.found_batch.resize(objects);
    for (std::uint16_t& v : mon.found_batch) v = in.below<std::uint16_t>(u16, "a batch");
    mon.batches = in.below<std::uint16_t>(u16, "a batch count");
  } else if ((flags & 4) != 0) {
    mon.waited.resize(agents);
    for (std::uint32_t& v : mon.waited) v = in.below<std::uint32_t>(u32, "a wait");
    mon.reached.resize(mon.waited.size());
    for (std::uint8_t& v : mon.reached) v = in.below<std::uint8_t>(2, "a reached flag");
    mon.found_batch.resize(objects);
    for (std::uint16_t& v : mon.found_batch) v = in.below<std::uint16_t>(u16, "a batch");
    mon.batches = in.below<std::uint16_t>(u16, "a batch count");
    mon.w_size.resize(mon.batches);
    mon.w_steady.resize(mon.batches);
    for (std::uint16_t b = 0; b < mon.batches; ++b) {
      mon.w_size[b] = in.below<std::uint16_t>(u16, "a batch size");
      mon.w_steady[b] = in.below<std::uint32_t>(u32, "a batch's steady count");
    }
  } else {
    mon = {};
  }
  if (!in.done()) in.malformed("bytes past the state");
}

}  // namespace sortcheck::model
