#include "model/state_codec.hpp"

#include <cassert>

namespace sortcheck::model {

namespace {

void put(std::vector<std::uint8_t>& out, std::uint64_t v) {
  while (v >= 0x80) {
    out.push_back(static_cast<std::uint8_t>(v | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<std::uint8_t>(v));
}

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  std::uint64_t get() {
    std::uint64_t v = 0;
    for (int shift = 0;; shift += 7) {
      assert(pos_ < bytes_.size());
      const std::uint8_t b = bytes_[pos_++];
      v |= static_cast<std::uint64_t>(b & 0x7F) << shift;
      if ((b & 0x80) == 0) return v;
    }
  }
  template <class T>
  T get_as() { return static_cast<T>(get()); }
  [[nodiscard]] bool done() const { return pos_ == bytes_.size(); }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
};

[[nodiscard]] bool position_implied(Phase p) { return p == Phase::Searching; }

}  // namespace

void encode_world_state(const World& world, const WorldState& s, std::vector<std::uint8_t>& out) {
  for (std::size_t a = 0; a < s.agents.size(); ++a) {
    const AgentState& g = s.agents[a];
    const bool implied = position_implied(g.phase) &&
                         g.pos == world.sweep(static_cast<AgentId>(a))[g.sweep];
    put(out, static_cast<std::uint64_t>(g.phase) << 1 | (implied ? 1 : 0));
    if (!implied) {
      put(out, static_cast<std::uint64_t>(g.pos.x));
      put(out, static_cast<std::uint64_t>(g.pos.y));
    }
    put(out, g.sweep);
    put(out, static_cast<std::uint16_t>(g.object + 1));
    put(out, g.partners);
  }
  for (const ObjectState& o : s.objects) {
    put(out, static_cast<std::uint64_t>(o.status));
    if (o.status == ObjectStatus::Carried) {
      put(out, static_cast<std::uint64_t>(o.pos.x));
      put(out, static_cast<std::uint64_t>(o.pos.y));
    }
  }
  put(out, s.held.size());
  for (const HeldHelp& h : s.held) {
    put(out, h.agent);
    put(out, h.object);
  }
  put(out, s.in_flight.size());
  for (const Envelope& e : s.in_flight) {
    put(out, e.to);
    put(out, e.from);
    put(out, static_cast<std::uint64_t>(e.age) << 3 | static_cast<std::uint64_t>(e.kind));
    put(out, static_cast<std::uint16_t>(e.object + 1));
    if (e.kind == MessageKind::WillHelp) {
      put(out, static_cast<std::uint64_t>(e.pos.x));
      put(out, static_cast<std::uint64_t>(e.pos.y));
    }
  }
  for (const std::uint64_t w : s.sub_fin) put(out, w);
  out.push_back(s.overflow ? 1 : 0);
}

WorldState decode_world_state(const World& world, std::span<const std::uint8_t> bytes) {
  Reader in(bytes);
  WorldState s;
  s.agents.resize(static_cast<std::size_t>(world.agent_count()));
  for (std::size_t a = 0; a < s.agents.size(); ++a) {
    AgentState& g = s.agents[a];
    const std::uint64_t head = in.get();
    g.phase = static_cast<Phase>(head >> 1);
    const bool implied = (head & 1) != 0;
    if (!implied) {
      g.pos.x = in.get_as<std::int32_t>();
      g.pos.y = in.get_as<std::int32_t>();
    }
    g.sweep = in.get_as<std::uint32_t>();
    if (implied) g.pos = world.sweep(static_cast<AgentId>(a))[g.sweep];
    g.object = static_cast<ObjectId>(in.get_as<std::uint16_t>() - 1);
    g.partners = in.get_as<std::uint16_t>();
  }
  s.objects.resize(static_cast<std::size_t>(world.object_count()));
  for (std::size_t o = 0; o < s.objects.size(); ++o) {
    ObjectState& obj = s.objects[o];
    obj.status = in.get_as<ObjectStatus>();
    const ObjectSpec& spec = world.object(static_cast<ObjectId>(o));
    if (obj.status == ObjectStatus::Carried) {
      obj.pos.x = in.get_as<std::int32_t>();
      obj.pos.y = in.get_as<std::int32_t>();
    } else {
      obj.pos = obj.status == ObjectStatus::Delivered ? spec.to : spec.at;
    }
  }
  s.held.resize(in.get());
  for (HeldHelp& h : s.held) {
    h.agent = in.get_as<AgentId>();
    h.object = in.get_as<ObjectId>();
  }
  s.in_flight.resize(in.get());
  for (Envelope& e : s.in_flight) {
    e.to = in.get_as<AgentId>();
    e.from = in.get_as<AgentId>();
    const std::uint64_t kind_age = in.get();
    e.kind = static_cast<MessageKind>(kind_age & 7);
    e.age = static_cast<std::uint8_t>(kind_age >> 3);
    e.object = static_cast<ObjectId>(in.get_as<std::uint16_t>() - 1);
    if (e.kind == MessageKind::WillHelp) {
      e.pos.x = in.get_as<std::int32_t>();
      e.pos.y = in.get_as<std::int32_t>();
    }
  }
  s.sub_fin.resize(static_cast<std::size_t>(world.agent_count() * world.sub_fin_words()));
  for (std::uint64_t& w : s.sub_fin) w = in.get();
  s.overflow = in.get() != 0;
  assert(in.done());
  return s;
}

}  // namespace sortcheck::model
