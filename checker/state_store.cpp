#include "checker/state_store.hpp"

#include <algorithm>
#include <cassert>
#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "checker/hash.hpp"
#include "checker/length_prefix.hpp"

namespace sortcheck::checker {

namespace {
constexpr int initial_bits = 10;
constexpr std::uint64_t empty_slot = ~std::uint64_t{0};
[[nodiscard]] std::uint64_t slot_of(std::uint64_t h, StateId id) {
  return (h & ~std::uint64_t{0xFFFFFFFF}) | id;
}
[[nodiscard]] StateId id_of(std::uint64_t slot) { return static_cast<StateId>(slot); }

/// Uninitialised memory for `count` values of T, on huge pages where the system offers them.
template <class T>
[[nodiscard]] PageBuffer<T> allocate_pages(std::size_t count) {
  constexpr std::size_t huge_page = std::size_t{1} << 21;
  const std::size_t bytes = count * sizeof(T);
  const std::size_t align = bytes >= huge_page ? huge_page : 64;
  void* p = std::aligned_alloc(align, (bytes + align - 1) / align * align);
  if (p == nullptr) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (align == huge_page) madvise(p, bytes, MADV_HUGEPAGE);  // Only a hint.
#endif
  return PageBuffer<T>(static_cast<T*>(p));
}

[[nodiscard]] PageBuffer<std::uint64_t> empty_table(std::size_t slots) {
  auto table = allocate_pages<std::uint64_t>(slots);
  std::fill(table.get(), table.get() + slots, empty_slot);
  return table;
}
}  // namespace

void PageFree::operator()(void* p) const noexcept { std::free(p); }

StateStore::StateStore()
    : table_(empty_table(std::size_t{1} << initial_bits)),
      mask_((std::size_t{1} << initial_bits) - 1),
      bits_(initial_bits) {}

std::span<const std::uint8_t> StateStore::bytes(StateId id) const {
  assert(id < size());
  const std::uint64_t where = records_[id].where;
  const std::uint8_t* p = arena_[where >> block_bits].get() + (where & (block_bytes - 1));
  return read_length_prefixed(p);
}

std::uint64_t StateStore::append(std::span<const std::uint8_t> bytes) {
  std::uint8_t prefix[max_length_prefix];
  const std::size_t n = write_length_prefix(bytes.size(), prefix);
  const std::size_t need = n + bytes.size();
  if (need > block_bytes) throw std::length_error("a state's encoding exceeds 2 MiB");
  if (arena_used_ + need > block_bytes) {
    arena_.push_back(allocate_pages<std::uint8_t>(block_bytes));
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
  if ((size() + 1) * 4 > (mask_ + 1) * 3) grow();
  const std::uint64_t h = hash_bytes(bytes);
  const std::uint64_t tag = h >> 32;
  for (std::size_t slot = h >> (64 - bits_);; slot = (slot + 1) & mask_) {
    const std::uint64_t entry = table_[slot];
    if (entry == empty_slot) {
      const auto new_id = static_cast<StateId>(size());
      assert(new_id != no_state && "state store full");
      table_[slot] = slot_of(h, new_id);
      records_.push_back({append(bytes), parent});
      return {new_id, true};
    }
    if ((entry >> 32) == tag && equal(id_of(entry), bytes)) return {id_of(entry), false};
  }
}

void StateStore::grow() {
  const int bits = bits_ + 1;
  const std::size_t mask = (std::size_t{1} << bits) - 1;
  auto table = empty_table(mask + 1);
  auto place = [&](std::uint64_t h, StateId id) {
    std::size_t slot = h >> (64 - bits);
    while (table[slot] != empty_slot) slot = (slot + 1) & mask;
    table[slot] = slot_of(h, id);
  };
  if (bits <= 32) {
    // The stored high hash half holds the new home: walk the old table in order, so the
    // new one fills nearly in order too.
    for (std::size_t slot = 0; slot <= mask_; ++slot)
      if (const std::uint64_t entry = table_[slot]; entry != empty_slot) place(entry, id_of(entry));
  } else {
    for (StateId id = 0; id < size(); ++id) place(hash_bytes(bytes(id)), id);
  }
  table_ = std::move(table);
  mask_ = mask;
  bits_ = bits;
}

std::size_t StateStore::memory_bytes() const {
  return arena_.size() * block_bytes + arena_.capacity() * sizeof(void*) + records_.memory_bytes() +
         (mask_ + 1) * sizeof(std::uint64_t);
}

}  // namespace sortcheck::checker
