#include "checker/state_store.hpp"

#include <algorithm>
#include <cassert>
#include <cstring>

#include "checker/hash.hpp"

namespace sortcheck::checker {

namespace {
constexpr std::size_t initial_slots = 1024;
[[nodiscard]] std::uint32_t tag_of(std::uint64_t h) { return static_cast<std::uint32_t>(h >> 32); }
}  // namespace

StateStore::StateStore()
    : offsets_{0}, table_(initial_slots, no_state), tags_(initial_slots, 0),
      mask_(initial_slots - 1) {}

std::span<const std::uint8_t> StateStore::bytes(StateId id) const {
  assert(id < size());
  return {arena_.data() + offsets_[id], static_cast<std::size_t>(offsets_[id + 1] - offsets_[id])};
}

bool StateStore::equal(StateId id, std::span<const std::uint8_t> bytes) const {
  const auto stored = this->bytes(id);
  return stored.size() == bytes.size() &&
         (bytes.empty() || std::memcmp(stored.data(), bytes.data(), bytes.size()) == 0);
}

std::pair<StateId, bool> StateStore::insert(std::span<const std::uint8_t> bytes, Parent parent) {
  // Keep the load factor at or below 3/4.
  if ((size() + 1) * 4 > table_.size() * 3) grow();
  const std::uint64_t h = hash_bytes(bytes);
  const std::uint32_t tag = tag_of(h);
  for (std::size_t slot = h & mask_;; slot = (slot + 1) & mask_) {
    const StateId id = table_[slot];
    if (id == no_state) {
      const auto new_id = static_cast<StateId>(size());
      assert(new_id != no_state && "state store full");
      table_[slot] = new_id;
      tags_[slot] = tag;
      arena_.insert(arena_.end(), bytes.begin(), bytes.end());
      offsets_.push_back(arena_.size());
      parents_.push_back(parent);
      return {new_id, true};
    }
    if (tags_[slot] == tag && equal(id, bytes)) return {id, false};
  }
}

void StateStore::grow() {
  const std::size_t slots = table_.size() * 2;
  std::vector<StateId> table(slots, no_state);
  std::vector<std::uint32_t> tags(slots, 0);
  const std::size_t mask = slots - 1;
  for (StateId id = 0; id < size(); ++id) {
    const std::uint64_t h = hash_bytes(bytes(id));
    std::size_t slot = h & mask;
    while (table[slot] != no_state) slot = (slot + 1) & mask;
    table[slot] = id;
    tags[slot] = tag_of(h);
  }
  table_ = std::move(table);
  tags_ = std::move(tags);
  mask_ = mask;
}

std::size_t StateStore::memory_bytes() const {
  return arena_.capacity() + offsets_.capacity() * sizeof(std::uint64_t) +
         parents_.capacity() * sizeof(Parent) + table_.capacity() * sizeof(StateId) +
         tags_.capacity() * sizeof(std::uint32_t);
}

}  // namespace sortcheck::checker
