#include "checker/state_store.hpp"

#include <algorithm>
#include <cassert>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "checker/hash.hpp"
#include "checker/length_prefix.hpp"
#include "checker/page_memory.hpp"
#include "checker/tree_store.hpp"

namespace sortcheck::checker {

namespace {
constexpr int initial_bits = 8;
}  // namespace

void PageFree::operator()(void* p) const noexcept { std::free(p); }

// ---- HashIndex -------------------------------------------------------------------------

PageBuffer<std::uint64_t> HashIndex::empty_table(std::size_t slots) {
  return filled_pages(slots, empty_slot);
}

HashIndex::HashIndex()
    : table_(empty_table(std::size_t{1} << initial_bits)),
      mask_((std::size_t{1} << initial_bits) - 1),
      bits_(initial_bits) {}

void HashIndex::place(std::uint64_t* table, std::size_t mask, int bits, std::uint64_t h,
                      StateId id) {
  std::size_t slot = h >> (64 - bits);
  while (table[slot] != empty_slot) slot = (slot + 1) & mask;
  table[slot] = (h & ~std::uint64_t{0xFFFFFFFF}) | id;
}

void HashIndex::install(PageBuffer<std::uint64_t> table, int bits) {
  table_ = std::move(table);
  bits_ = bits;
  mask_ = (std::size_t{1} << bits) - 1;
}

void HashIndex::regrow_from_slots() {
  const int bits = bits_ + 1;
  const std::size_t mask = (std::size_t{1} << bits) - 1;
  auto table = empty_table(mask + 1);
  for (std::size_t slot = 0; slot <= mask_; ++slot)
    if (const std::uint64_t entry = table_[slot]; entry != empty_slot)
      place(table.get(), mask, bits, entry, static_cast<StateId>(entry));
  install(std::move(table), bits);
}

// ---- ByteTable -------------------------------------------------------------------------

std::span<const std::uint8_t> ByteTable::bytes(StateId id) const {
  assert(id < size());
  const std::uint64_t where = where_[id];
  const std::uint8_t* p = arena_[where >> block_bits].get() + (where & (block_bytes - 1));
  return read_length_prefixed(p);
}

std::uint64_t ByteTable::append(std::span<const std::uint8_t> bytes) {
  std::uint8_t prefix[max_length_prefix];
  const std::size_t n = write_length_prefix(bytes.size(), prefix);
  const std::size_t need = n + bytes.size();
  if (arena_used_ + need > arena_capacity_) {
    // Blocks grow from 4 KiB to 2 MiB: a store of many small tables stays small. A state
    // larger than that gets a block of its own, at offset 0.
    const std::size_t next = std::size_t{4096} << std::min<std::size_t>(arena_.size(), 9);
    arena_capacity_ = std::max(need, std::min(block_bytes, next));
    arena_.push_back(allocate_pages<std::uint8_t>(arena_capacity_));
    arena_bytes_ += arena_capacity_;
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

std::pair<StateId, bool> ByteTable::insert(std::span<const std::uint8_t> bytes, std::uint64_t h) {
  const auto found = index_.find_or_add(
      h, size(),
      [&](StateId id) {
        const auto stored = this->bytes(id);
        return stored.size() == bytes.size() &&
               tree_detail::same_bytes(stored.data(), bytes.data(), bytes.size());
      },
      [&](StateId id) { return hash_bytes(this->bytes(id)); });
  if (found.second) {
    assert(found.first != no_state && "table full");
    where_.push_back(append(bytes));
  }
  return found;
}

std::size_t ByteTable::memory_bytes() const {
  return arena_bytes_ + arena_.capacity() * sizeof(void*) + where_.memory_bytes() +
         index_.memory_bytes();
}

// ---- StateStore ------------------------------------------------------------------------

std::pair<StateId, bool> StateStore::insert(std::span<const std::uint8_t> bytes, Parent parent) {
  const auto found = table_.insert(bytes, hash_bytes(bytes));
  if (found.second) parents_.push_back(parent);
  return found;
}

void StateStore::read(StateId id, std::vector<std::uint8_t>& out) const {
  const auto b = bytes(id);
  out.assign(b.begin(), b.end());
}

}  // namespace sortcheck::checker
