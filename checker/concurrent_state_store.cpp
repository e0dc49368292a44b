#include "checker/concurrent_state_store.hpp"

#include <cassert>
#include <cstring>
#include <stdexcept>

#include "checker/hash.hpp"
#include "checker/length_prefix.hpp"

namespace sortcheck::checker {

namespace {
constexpr std::size_t initial_slots = 64;  // Per shard.
}  // namespace

ConcurrentStateStore::ConcurrentStateStore(std::size_t workers)
    : shards_(std::make_unique<Shard[]>(shards)),
      arenas_(workers == 0 ? 1 : workers),
      record_blocks_(std::make_unique<std::atomic<Record*>[]>(record_blocks)) {
  for (std::size_t k = 0; k < shards; ++k) {
    shards_[k].table.assign(initial_slots, no_state);
    shards_[k].tags.assign(initial_slots, 0);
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
  if ((shard.count + 1) * 4 > shard.table.size() * 3) grow(shard);
  for (std::size_t slot = tag & shard.mask;; slot = (slot + 1) & shard.mask) {
    const StateId id = shard.table[slot];
    if (id == no_state) break;
    if (shard.tags[slot] == tag && equal(id, bytes)) return {id, false};
  }
  // New: append to this worker's arena, take an id, publish it in the shard.
  std::uint8_t prefix[max_length_prefix];
  const std::size_t n = write_length_prefix(bytes.size(), prefix);
  const std::size_t need = n + bytes.size();
  if (need > block_bytes) throw std::length_error("a state's encoding exceeds 1 MiB");
  const std::size_t raw_id = next_id_.fetch_add(1, std::memory_order_acq_rel);
  if (raw_id >= no_state) throw std::length_error("state store full (2^32 - 1 states)");
  const auto id = static_cast<StateId>(raw_id);
  Arena& arena = arenas_.at(worker);
  if (arena.used + need > block_bytes) {
    arena.blocks.push_back(std::make_unique_for_overwrite<std::uint8_t[]>(block_bytes));
    arena.used = 0;
  }
  std::uint8_t* p = arena.blocks.back().get() + arena.used;
  std::memcpy(p, prefix, n);
  if (!bytes.empty()) std::memcpy(p + n, bytes.data(), bytes.size());
  arena.used += need;
  arena.payload += bytes.size();
  set_record(id, {p, parent});
  std::size_t slot = tag & shard.mask;
  while (shard.table[slot] != no_state) slot = (slot + 1) & shard.mask;
  shard.table[slot] = id;
  shard.tags[slot] = tag;
  ++shard.count;
  return {id, true};
}

void ConcurrentStateStore::grow(Shard& shard) {
  const std::size_t slots = shard.table.size() * 2;
  std::vector<StateId> table(slots, no_state);
  std::vector<std::uint32_t> tags(slots, 0);
  const std::size_t mask = slots - 1;
  for (std::size_t old = 0; old < shard.table.size(); ++old) {
    if (shard.table[old] == no_state) continue;
    std::size_t slot = shard.tags[old] & mask;
    while (table[slot] != no_state) slot = (slot + 1) & mask;
    table[slot] = shard.table[old];
    tags[slot] = shard.tags[old];
  }
  shard.table = std::move(table);
  shard.tags = std::move(tags);
  shard.mask = mask;
}

std::size_t ConcurrentStateStore::memory_bytes() const {
  std::size_t total = record_blocks * sizeof(std::atomic<Record*>) + shards * sizeof(Shard);
  for (std::size_t b = 0; b < record_blocks; ++b)
    if (record_blocks_[b].load(std::memory_order_relaxed) != nullptr)
      total += records_per_block * sizeof(Record);
  for (std::size_t k = 0; k < shards; ++k)
    total += shards_[k].table.capacity() * sizeof(StateId) +
             shards_[k].tags.capacity() * sizeof(std::uint32_t);
  for (const Arena& a : arenas_)
    total += a.blocks.size() * block_bytes + a.blocks.capacity() * sizeof(void*);
  return total;
}

std::size_t ConcurrentStateStore::payload_bytes() const {
  std::size_t total = 0;
  for (const Arena& a : arenas_) total += a.payload;
  return total;
}

}  // namespace sortcheck::checker
