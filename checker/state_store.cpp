#include "checker/state_store.hpp"

#include <algorithm>
#include <cassert>
#include <cstring>
#include <stdexcept>

#include "checker/hash.hpp"

namespace sortcheck::checker {

namespace {
constexpr std::size_t initial_slots = 1024;
[[nodiscard]] std::uint32_t tag_of(std::uint64_t h) { return static_cast<std::uint32_t>(h >> 32); }
}  // namespace

StateStore::StateStore()
    : table_(initial_slots, no_state), tags_(initial_slots, 0), mask_(initial_slots - 1) {}

std::span<const std::uint8_t> StateStore::bytes(StateId id) const {
  assert(id < size());
  const std::uint64_t where = records_[id].where;
  const std::uint8_t* p = arena_[where >> block_bits].get() + (where & (block_bytes - 1));
  std::size_t length = 0;
  for (int shift = 0;; shift += 7) {  // LEB128 length prefix.
    const std::uint8_t b = *p++;
    length |= static_cast<std::size_t>(b & 0x7F) << shift;
    if ((b & 0x80) == 0) break;
  }
  return {p, length};
}

std::uint64_t StateStore::append(std::span<const std::uint8_t> bytes) {
  std::uint8_t prefix[10];
  std::size_t n = 0;
  for (std::size_t v = bytes.size();; v >>= 7) {
    prefix[n++] = static_cast<std::uint8_t>((v & 0x7F) | (v >= 0x80 ? 0x80 : 0));
    if (v < 0x80) break;
  }
  const std::size_t need = n + bytes.size();
  if (need > block_bytes) throw std::length_error("a state's encoding exceeds 1 MiB");
  if (arena_used_ + need > block_bytes) {
    arena_.push_back(std::make_unique_for_overwrite<std::uint8_t[]>(block_bytes));
    arena_used_ = 0;
  }
  std::uint8_t* p = arena_.back().get() + arena_used_;
  std::memcpy(p, prefix, n);
  if (!bytes.empty()) std::memcpy(p + n, bytes.data(), bytes.size());
  const std::uint64_t where =
      (static_cast<std::uint64_t>(arena_.size() - 1) << block_bits) | arena_used_;
  arena_used_ += need;
  payload_ += bytes.size();
  return where;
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
      records_.push_back({append(bytes), parent});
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
  return arena_.size() * block_bytes + arena_.capacity() * sizeof(void*) + records_.memory_bytes() +
         table_.capacity() * sizeof(StateId) + tags_.capacity() * sizeof(std::uint32_t);
}

}  // namespace sortcheck::checker
