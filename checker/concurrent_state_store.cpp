#include "checker/concurrent_state_store.hpp"

#include <algorithm>
#include <cassert>
#include <cstring>
#include <stdexcept>

#include "checker/concurrent_tree_store.hpp"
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
  const std::size_t raw_id = next_id_.fetch_add(1, std::memory_order_acq_rel);
  if (raw_id >= no_state) throw std::length_error("state store full (2^32 - 1 states)");
  const auto id = static_cast<StateId>(raw_id);
  // A state larger than a block gets a block of its own.
  const std::uint8_t* p = arenas_.at(worker).append(bytes, block_bytes);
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
  for (const PrefixedArena& a : arenas_) total += a.bytes + a.blocks.capacity() * sizeof(void*);
  return total;
}

std::size_t ConcurrentStateStore::payload_bytes() const {
  std::size_t total = 0;
  for (const PrefixedArena& a : arenas_) total += a.payload;
  return total;
}

}  // namespace sortcheck::checker

// ---- ConcurrentIndex, ConcurrentTreeStore (checker/concurrent_tree_store.hpp) ----------

namespace sortcheck::checker {

namespace {
constexpr std::size_t index_initial_slots = 16;  // Per shard.
}  // namespace

ConcurrentIndex::ConcurrentIndex() : shards_(std::make_unique<Shard[]>(shard_count)) {
  for (std::size_t k = 0; k < shard_count; ++k)
    shards_[k].table.store(
        new Table{index_initial_slots - 1, filled_pages(index_initial_slots, empty_slot)},
        std::memory_order_relaxed);
}

ConcurrentIndex::~ConcurrentIndex() {
  reclaim();
  for (std::size_t k = 0; k < shard_count; ++k)
    delete shards_[k].table.load(std::memory_order_relaxed);
}

void ConcurrentIndex::grow(Shard& shard) {
  // The home is the tag's low bits: growing re-homes every slot from itself.
  Table* old = shard.table.load(std::memory_order_relaxed);
  const std::size_t slots = (old->mask + 1) * 2, mask = slots - 1;
  auto table = std::make_unique<Table>(Table{mask, filled_pages(slots, empty_slot)});
  for (std::size_t s = 0; s <= old->mask; ++s) {
    const std::uint64_t entry = load(old->slots[s]);
    if (entry == empty_slot) continue;
    std::size_t slot = (entry >> 32) & mask;
    while (table->slots[slot] != empty_slot) slot = (slot + 1) & mask;
    table->slots[slot] = entry;
  }
  shard.retired.push_back(old);  // Lookups may still be reading it.
  shard.table.store(table.release(), std::memory_order_release);
}

void ConcurrentIndex::reclaim() {
  for (std::size_t k = 0; k < shard_count; ++k) {
    for (Table* t : shards_[k].retired) delete t;
    shards_[k].retired.clear();
  }
}

std::size_t ConcurrentIndex::memory_bytes() const {
  std::size_t total = shard_count * sizeof(Shard);
  for (std::size_t k = 0; k < shard_count; ++k)
    total += (shards_[k].table.load(std::memory_order_relaxed)->mask + 1) * sizeof(std::uint64_t);
  return total;
}

ConcurrentTreeStore::ConcurrentTreeStore(std::size_t parts, std::size_t workers)
    : layout_(parts),
      leaves_(parts),
      nodes_(layout_.nodes.size()),
      workers_(workers == 0 ? 1 : workers) {
  for (Worker& w : workers_) {
    w.arenas.resize(parts);
    w.recent.resize(layout_.nodes.size());
    w.ids.resize(layout_.slots());
    w.base_ids.assign(layout_.slots(), no_state);
    w.base_ends.assign(parts, 0);
  }
}

ConcurrentTreeStore::~ConcurrentTreeStore() = default;

const std::uint8_t* ConcurrentTreeStore::append(PrefixedArena& arena,
                                                std::span<const std::uint8_t> bytes) {
  // Blocks grow from 4 KiB to 1 MiB, as a ByteTable's; a larger part gets its own.
  constexpr std::size_t block_bytes = std::size_t{1} << 20;
  const std::size_t next = std::size_t{4096} << std::min<std::size_t>(arena.blocks.size(), 8);
  return arena.append(bytes, std::min(block_bytes, next));
}

std::pair<StateId, bool> ConcurrentTreeStore::insert(std::size_t worker,
                                                     std::span<const std::uint8_t> bytes,
                                                     std::span<const std::uint32_t> part_ends,
                                                     Parent parent) {
  using tree_detail::hash_pair, tree_detail::pair_of, tree_detail::same_as_base,
      tree_detail::same_bytes;
  assert(part_ends.size() == leaves_.size() && part_ends.back() == bytes.size());
  Worker& me = workers_[worker];
  const std::size_t k = leaves_.size(), root = layout_.root();
  StateId* const ids = me.ids.data();
  const StateId* const base_ids = me.base_ids.data();
  const std::uint8_t* const base = me.base_bytes.data();
  // The root's entry also gets its parent, before its id is published.
  const auto write_parent = [&](std::size_t slot, StateId id) {
    if (slot == root) parents_.at(id) = parent;
  };
  std::pair<StateId, bool> found{};
  bool changed = false;  // Some part differs from the base's.
  std::uint32_t begin = 0, base_begin = 0;
  for (std::size_t leaf = 0; leaf < k; ++leaf) {
    const std::uint32_t end = part_ends[leaf], base_end = me.base_ends[leaf];
    const std::uint32_t size = end - begin;
    const auto part = bytes.subspan(begin, size);
    if (same_as_base(base_ids[leaf], part, base + base_begin, base_end - base_begin)) {
      found = {base_ids[leaf], false};
    } else {
      Leaf& table = leaves_[leaf];
      found = table.index.find_or_add(
          hash_bytes(part),
          [&](StateId id) {
            const auto stored = read_length_prefixed(table.where[id]);
            return stored.size() == size && same_bytes(stored.data(), part.data(), size);
          },
          [&](StateId id) {
            table.where.at(id) = append(me.arenas[leaf], part);
            write_parent(leaf, id);
          });
      changed = true;
    }
    ids[leaf] = found.first;
    begin = end;
    base_begin = base_end;
  }
  if (!changed) return {base_ids[root], false};  // The base itself.
  for (std::size_t n = 0; n < nodes_.size(); ++n) {
    const auto [left_slot, right_slot] = layout_.nodes[n];
    const StateId left = ids[left_slot], right = ids[right_slot];
    if (left == base_ids[left_slot] && right == base_ids[right_slot]) {
      found = {base_ids[k + n], false};
    } else {
      Node& table = nodes_[n];
      const std::uint64_t pair = pair_of(left, right), h = hash_pair(pair);
      if (const StateId cached = me.recent[n].find(pair, h); cached != no_state) {
        found = {cached, false};
      } else {
        found = table.index.find_or_add(
            h, [&](StateId id) { return table.pairs[id] == pair; },
            [&](StateId id) {
              table.pairs.at(id) = pair;
              write_parent(k + n, id);
            });
        me.recent[n].remember(pair, h, found.first);
      }
    }
    ids[k + n] = found.first;
  }
  return found;  // The root's.
}

void ConcurrentTreeStore::append_bytes(Worker& me, std::size_t slot, StateId id,
                                       std::vector<std::uint8_t>& out) {
  me.base_ids[slot] = id;
  if (slot < layout_.parts) {
    const auto b = read_length_prefixed(leaves_[slot].where[id]);
    out.insert(out.end(), b.begin(), b.end());
    me.base_ends[slot] = static_cast<std::uint32_t>(out.size());  // Leaves come in order.
    return;
  }
  const auto [left, right] = layout_.nodes[slot - layout_.parts];
  const std::uint64_t pair = nodes_[slot - layout_.parts].pairs[id];
  append_bytes(me, left, static_cast<StateId>(pair), out);
  append_bytes(me, right, static_cast<StateId>(pair >> 32), out);
}

void ConcurrentTreeStore::read(std::size_t worker, StateId id, std::vector<std::uint8_t>& out) {
  assert(id < size());
  Worker& me = workers_[worker];
  out.clear();
  append_bytes(me, layout_.root(), id, out);
  me.base_bytes = out;
}

void ConcurrentTreeStore::reclaim() {
  for (Leaf& leaf : leaves_) leaf.index.reclaim();
  for (Node& node : nodes_) node.index.reclaim();
}

std::size_t ConcurrentTreeStore::memory_bytes() const {
  std::size_t total = parents_.memory_bytes();
  for (const Leaf& leaf : leaves_) total += leaf.index.memory_bytes() + leaf.where.memory_bytes();
  for (const Node& node : nodes_) total += node.index.memory_bytes() + node.pairs.memory_bytes();
  for (const Worker& w : workers_)
    for (const PrefixedArena& a : w.arenas) total += a.bytes + a.blocks.capacity() * sizeof(void*);
  for (const Worker& w : workers_) total += w.recent.size() * RecentPairs::memory_bytes();
  return total;
}

std::size_t ConcurrentTreeStore::payload_bytes() const {
  std::size_t total = 0;
  for (const Worker& w : workers_)
    for (const PrefixedArena& a : w.arenas) total += a.payload;
  return total;
}

}  // namespace sortcheck::checker
