#include "checker/concurrent_state_store.hpp"

#include <algorithm>
#include <cassert>
#include <cstring>
#include <stdexcept>

#include "checker/hash.hpp"
#include "checker/length_prefix.hpp"
#include "checker/page_memory.hpp"

namespace sortcheck::checker {

namespace {
constexpr std::size_t initial_slots = 64;  // Per shard.
constexpr std::uint64_t empty_slot = ~std::uint64_t{0};
[[nodiscard]] std::uint32_t tag_of(std::uint64_t slot) {
  return static_cast<std::uint32_t>(slot >> 32);
}
[[nodiscard]] StateId id_of(std::uint64_t slot) { return static_cast<StateId>(slot); }
}  // namespace

ConcurrentStateStore::ConcurrentStateStore(std::size_t workers)
    : shards_(std::make_unique<Shard[]>(shards)),
      arenas_(workers == 0 ? 1 : workers),
      record_blocks_(std::make_unique<std::atomic<Record*>[]>(record_blocks)) {
  for (std::size_t k = 0; k < shards; ++k) {
    shards_[k].table = filled_pages(initial_slots, empty_slot);
    shards_[k].mask = initial_slots - 1;
  }
  for (std::size_t b = 0; b < record_blocks; ++b)
    record_blocks_[b].store(nullptr, std::memory_order_relaxed);
}

ConcurrentStateStore::~ConcurrentStateStore() {
  for (std::size_t b = 0; b < record_blocks; ++b) delete[] record_blocks_[b].load();
}

std::span<const std::uint8_t> ConcurrentStateStore::bytes(StateId id) const {
  assert(id < size());
  const std::uint8_t* p = record(id).data;
  return read_length_prefixed(p);
}

void ConcurrentStateStore::set_record(StateId id, const Record& r) {
  auto& slot = record_blocks_[id >> record_bits];
  Record* block = slot.load(std::memory_order_acquire);
  if (block == nullptr) {
    auto* fresh = new Record[records_per_block];
    if (slot.compare_exchange_strong(block, fresh, std::memory_order_acq_rel))
      block = fresh;
    else
      delete[] fresh;  // Another thread's block won; `block` now holds it.
  }
  block[id & (records_per_block - 1)] = r;
}

bool ConcurrentStateStore::equal(StateId id, std::span<const std::uint8_t> bytes) const {
  const auto stored = this->bytes(id);
  return stored.size() == bytes.size() &&
         (bytes.empty() || std::memcmp(stored.data(), bytes.data(), bytes.size()) == 0);
}

std::pair<StateId, bool> ConcurrentStateStore::insert(std::size_t worker,
                                                      std::span<const std::uint8_t> bytes,
                                                      Parent parent) {
  const std::uint64_t h = hash_bytes(bytes);
  Shard& shard = shards_[h & (shards - 1)];
  // The 32 hash bits above the shard's: the home slot is their low bits, so growing
  // rehashes from the tags alone, never touching the states.
  const auto tag = static_cast<std::uint32_t>(h >> shard_bits);
  const std::lock_guard lock(shard.mutex);
  if ((shard.count + 1) * 4 > (shard.mask + 1) * 3) grow(shard);
  for (std::size_t slot = tag & shard.mask;; slot = (slot + 1) & shard.mask) {
    const std::uint64_t entry = shard.table[slot];
    if (entry == empty_slot) break;
    if (tag_of(entry) == tag && equal(id_of(entry), bytes)) return {id_of(entry), false};
  }
  // New: append to this worker's arena, take an id, publish it in the shard.
  std::uint8_t prefix[max_length_prefix];
  const std::size_t n = write_length_prefix(bytes.size(), prefix);
  const std::size_t need = n + bytes.size();
  const std::size_t raw_id = next_id_.fetch_add(1, std::memory_order_acq_rel);
  if (raw_id >= no_state) throw std::length_error("state store full (2^32 - 1 states)");
  const auto id = static_cast<StateId>(raw_id);
  Arena& arena = arenas_.at(worker);
  if (arena.used + need > arena.capacity) {
    // A state larger than a block gets a block of its own.
    arena.capacity = std::max(need, block_bytes);
    arena.blocks.push_back(std::make_unique_for_overwrite<std::uint8_t[]>(arena.capacity));
    arena.bytes += arena.capacity;
    arena.used = 0;
  }
  std::uint8_t* p = arena.blocks.back().get() + arena.used;
  std::memcpy(p, prefix, n);
  if (!bytes.empty()) std::memcpy(p + n, bytes.data(), bytes.size());
  arena.used += need;
  arena.payload += bytes.size();
  set_record(id, {p, parent});
  std::size_t slot = tag & shard.mask;
  while (shard.table[slot] != empty_slot) slot = (slot + 1) & shard.mask;
  shard.table[slot] = static_cast<std::uint64_t>(tag) << 32 | id;
  ++shard.count;
  return {id, true};
}

void ConcurrentStateStore::grow(Shard& shard) {
  // The home is the tag's low bits: growing re-homes every slot from itself.
  const std::size_t slots = (shard.mask + 1) * 2, mask = slots - 1;
  auto table = filled_pages(slots, empty_slot);
  for (std::size_t old = 0; old <= shard.mask; ++old) {
    const std::uint64_t entry = shard.table[old];
    if (entry == empty_slot) continue;
    std::size_t slot = tag_of(entry) & mask;
    while (table[slot] != empty_slot) slot = (slot + 1) & mask;
    table[slot] = entry;
  }
  shard.table = std::move(table);
  shard.mask = mask;
}

std::size_t ConcurrentStateStore::memory_bytes() const {
  std::size_t total = record_blocks * sizeof(std::atomic<Record*>) + shards * sizeof(Shard);
  for (std::size_t b = 0; b < record_blocks; ++b)
    if (record_blocks_[b].load(std::memory_order_relaxed) != nullptr)
      total += records_per_block * sizeof(Record);
  for (std::size_t k = 0; k < shards; ++k) total += (shards_[k].mask + 1) * sizeof(std::uint64_t);
  for (const Arena& a : arenas_) total += a.bytes + a.blocks.capacity() * sizeof(void*);
  return total;
}

std::size_t ConcurrentStateStore::payload_bytes() const {
  std::size_t total = 0;
  for (const Arena& a : arenas_) total += a.payload;
  return total;
}

}  // namespace sortcheck::checker
