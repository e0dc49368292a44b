#pragma once
/// The parallel search's visited set for a model that splits its encoding (`HasParts`): the
/// tree of shared parts of `TreeStore` (checker/tree_store.hpp), safe for concurrent
/// `insert` from several threads. Full states, dense ids in insertion order, a parent per
/// state, as `ConcurrentStateStore`, at about the memory of the one-thread `TreeStore`.
///
/// Each table (a leaf's parts, a node's pairs of child ids) is a `ConcurrentIndex`: shards
/// by hash bits, each an open-addressing table whose lookups take no lock (an entry is
/// published by one release store of its slot, after its data is written), while adding
/// an entry or doubling a shard takes the shard's lock. Ids come from one atomic counter
/// per table, taken under the shard's lock once the entry is known to be absent, so every
/// root id handed out during a BFS level is at least the store's size when it began. Data
/// by id lives in `ConcurrentArray`s, whose blocks never move.

#include <atomic>
#include <bit>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "checker/length_prefix.hpp"
#include "checker/state_store.hpp"
#include "checker/tree_store.hpp"

namespace sortcheck::checker {

/// An array by id whose entry `id` is written once, by the thread that took `id`, before
/// it publishes `id`; any thread that saw `id` published may read it. Blocks of 4096
/// entries under a two-level directory, made on first use: nothing ever moves.
template <class T>
class ConcurrentArray {
 public:
  ConcurrentArray() : top_(std::make_unique<std::atomic<Page*>[]>(top_size)) {}
  ~ConcurrentArray() {
    for (std::size_t t = 0; t < top_size; ++t)
      if (Page* page = top_[t].load(std::memory_order_relaxed)) {
        for (auto& block : page->blocks) delete[] block.load(std::memory_order_relaxed);
        delete page;
      }
  }
  ConcurrentArray(const ConcurrentArray&) = delete;
  ConcurrentArray& operator=(const ConcurrentArray&) = delete;

  /// Entry `id` for writing, its block made if needed.
  T& at(std::size_t id) {
    Page& page = made(top_[id >> (block_bits + page_bits)]);
    return made(page.blocks[(id >> block_bits) & (page_size - 1)])[id & (block_size - 1)];
  }
  [[nodiscard]] const T& operator[](std::size_t id) const {
    const Page* page = top_[id >> (block_bits + page_bits)].load(std::memory_order_acquire);
    const T* block =
        page->blocks[(id >> block_bits) & (page_size - 1)].load(std::memory_order_acquire);
    return block[id & (block_size - 1)];
  }
  [[nodiscard]] std::size_t memory_bytes() const {
    return top_size * sizeof(void*) + pages_.load(std::memory_order_relaxed) * sizeof(Page) +
           blocks_.load(std::memory_order_relaxed) * block_size * sizeof(T);
  }

 private:
  static constexpr int block_bits = 12, page_bits = 10, top_bits = 32 - block_bits - page_bits;
  static constexpr std::size_t block_size = std::size_t{1} << block_bits,
                               page_size = std::size_t{1} << page_bits,
                               top_size = std::size_t{1} << top_bits;
  struct Page {
    std::atomic<T*> blocks[page_size] = {};
  };
  /// The block or page `slot` points to, made by this thread unless another one was first.
  T* made(std::atomic<T*>& slot) {
    T* p = slot.load(std::memory_order_acquire);
    if (p != nullptr) return p;
    auto mine = std::make_unique<T[]>(block_size);
    if (!slot.compare_exchange_strong(p, mine.get(), std::memory_order_acq_rel)) return p;
    blocks_.fetch_add(1, std::memory_order_relaxed);
    return mine.release();
  }
  Page& made(std::atomic<Page*>& slot) {
    Page* p = slot.load(std::memory_order_acquire);
    if (p != nullptr) return *p;
    auto mine = std::make_unique<Page>();
    if (!slot.compare_exchange_strong(p, mine.get(), std::memory_order_acq_rel)) return *p;
    pages_.fetch_add(1, std::memory_order_relaxed);
    return *mine.release();
  }

  std::unique_ptr<std::atomic<Page*>[]> top_;
  std::atomic<std::size_t> pages_{0}, blocks_{0};
};

/// A small lock for a shard's rare writes: a test-and-set that yields while it waits (the
/// machine may be shared, and the holder descheduled).
class SpinLock {
 public:
  void lock() {
    while (locked_.exchange(true, std::memory_order_acquire))
      while (locked_.load(std::memory_order_relaxed)) std::this_thread::yield();
  }
  void unlock() { locked_.store(false, std::memory_order_release); }

 private:
  std::atomic<bool> locked_{false};
};

/// A hash index from 64-bit hashes to dense ids, safe for concurrent use: lookups read
/// slots with acquire loads and take no lock; an absent entry is added under its shard's
/// lock. A slot holds 32 hash bits beside the id, as `HashIndex`'s, so a shard doubles
/// from its slots alone. A doubled shard's old table is kept until `reclaim`, for the
/// lookups that may still read it (they find what it held, or go on to the lock).
class ConcurrentIndex {
 public:
  ConcurrentIndex();
  ~ConcurrentIndex();
  ConcurrentIndex(const ConcurrentIndex&) = delete;
  ConcurrentIndex& operator=(const ConcurrentIndex&) = delete;

  /// The id of the entry with hash `h` for which `same(id)` holds; if none, a new id is
  /// taken, `write(id)` stores the entry's data, and only then is the id published.
  template <class Same, class Write>
  std::pair<StateId, bool> find_or_add(std::uint64_t h, Same same, Write write) {
    Shard& shard = shards_[h & (shard_count - 1)];
    const auto tag = static_cast<std::uint32_t>(h >> shard_bits);
    const Table* seen = shard.table.load(std::memory_order_acquire);
    if (const StateId id = find(*seen, tag, same); id != no_state) return {id, false};
    const std::lock_guard lock(shard.lock);
    if ((shard.count + 1) * 4 > (shard.table.load(std::memory_order_relaxed)->mask + 1) * 3)
      grow(shard);
    Table& table = *shard.table.load(std::memory_order_relaxed);
    std::size_t slot = tag & table.mask;
    // Entries added since the lock-free look (or in a newer table) are checked again.
    for (;; slot = (slot + 1) & table.mask) {
      const std::uint64_t entry = load(table.slots[slot]);
      if (entry == empty_slot) break;
      if ((entry >> 32) == tag && same(static_cast<StateId>(entry)))
        return {static_cast<StateId>(entry), false};
    }
    const std::size_t raw = next_id_.fetch_add(1, std::memory_order_relaxed);
    if (raw >= no_state) throw std::length_error("state store full (2^32 - 1 entries)");
    const auto id = static_cast<StateId>(raw);
    write(id);
    std::atomic_ref(table.slots[slot])
        .store(static_cast<std::uint64_t>(tag) << 32 | id, std::memory_order_release);
    ++shard.count;
    return {id, true};
  }

  /// Entries added (the next id); exact once no insert runs.
  [[nodiscard]] std::size_t size() const { return next_id_.load(std::memory_order_acquire); }
  /// Frees the tables that doublings replaced; call when no lookup runs.
  void reclaim();
  /// Bytes of the current tables; call when no insert runs.
  [[nodiscard]] std::size_t memory_bytes() const;

 private:
  /// Few shards: a shard's table passes 2 MiB (a huge page) early, and a big table on
  /// small pages misses the TLB on most probes. Two workers seldom want one shard's lock.
  static constexpr int shard_bits = 3;
  static constexpr std::size_t shard_count = std::size_t{1} << shard_bits;
  static constexpr std::uint64_t empty_slot = ~std::uint64_t{0};
  struct Table {
    std::size_t mask = 0;  ///< Slots - 1.
    PageBuffer<std::uint64_t> slots;
  };
  /// The table, read by every lookup, has a cache line of its own: the writes under the
  /// lock do not take it from the other workers' caches.
  struct alignas(64) Shard {
    std::atomic<Table*> table{nullptr};
    alignas(64) SpinLock lock;
    std::size_t count = 0;        ///< Entries; under the lock.
    std::vector<Table*> retired;  ///< Replaced tables; under the lock.
  };

  [[nodiscard]] static std::uint64_t load(const std::uint64_t& slot) {
    // The slots are written through atomic_ref only; const_cast: atomic_ref<const T> is C++26.
    return std::atomic_ref(const_cast<std::uint64_t&>(slot)).load(std::memory_order_acquire);
  }
  template <class Same>
  [[nodiscard]] static StateId find(const Table& table, std::uint32_t tag, Same& same) {
    for (std::size_t slot = tag & table.mask;; slot = (slot + 1) & table.mask) {
      const std::uint64_t entry = load(table.slots[slot]);
      if (entry == empty_slot) return no_state;
      if ((entry >> 32) == tag && same(static_cast<StateId>(entry)))
        return static_cast<StateId>(entry);
    }
  }
  /// Doubles `shard`'s table; under its lock.
  static void grow(Shard& shard);

  std::unique_ptr<Shard[]> shards_;
  alignas(64) std::atomic<std::size_t> next_id_{0};
};

/// The tree store for concurrent workers 0..workers-1; worker `w`'s `read` and `insert`
/// run on one thread at a time (its base, the state it read last, is its own).
class ConcurrentTreeStore {
 public:
  ConcurrentTreeStore(std::size_t parts, std::size_t workers);
  ~ConcurrentTreeStore();
  ConcurrentTreeStore(const ConcurrentTreeStore&) = delete;
  ConcurrentTreeStore& operator=(const ConcurrentTreeStore&) = delete;

  /// Inserts the state `bytes`, whose part k ends at `part_ends[k]`, if absent. Returns
  /// its id and whether it was new. As `TreeStore::insert`, relative to worker's base.
  std::pair<StateId, bool> insert(std::size_t worker, std::span<const std::uint8_t> bytes,
                                  std::span<const std::uint32_t> part_ends, Parent parent);
  /// The bytes of state `id` (which this thread saw inserted, or was synchronized with
  /// since), into `out`; it becomes worker's base.
  void read(std::size_t worker, StateId id, std::vector<std::uint8_t>& out);
  [[nodiscard]] Parent parent(StateId id) const { return parents_[id]; }
  [[nodiscard]] std::size_t size() const { return root().size(); }

  /// Frees what the tables' doublings left; call between two levels, when no worker runs.
  void reclaim();
  /// Bytes held by the store's containers; call when no insert runs.
  [[nodiscard]] std::size_t memory_bytes() const;
  /// Bytes of the distinct parts alone; call when no insert runs.
  [[nodiscard]] std::size_t payload_bytes() const;

 private:
  /// Parts of one leaf: each worker appends its new ones to its own arena.
  struct Leaf {
    ConcurrentIndex index;
    ConcurrentArray<const std::uint8_t*> where;  ///< The length prefix, then the bytes.
  };
  struct Node {
    ConcurrentIndex index;
    ConcurrentArray<std::uint64_t> pairs;  ///< Right id << 32 | left id.
  };
  struct alignas(64) Worker {
    std::vector<PrefixedArena> arenas;  ///< One per leaf.
    std::vector<RecentPairs> recent;  ///< One per node: this worker's pairs met last.
    std::vector<StateId> ids;   ///< Scratch: the leaf ids, then the node ids, of one insert.
    // The base: its bytes, where its parts end, its leaf and node ids (laid out as ids).
    std::vector<std::uint8_t> base_bytes;
    std::vector<std::uint32_t> base_ends;
    std::vector<StateId> base_ids;
  };

  [[nodiscard]] const ConcurrentIndex& root() const {
    return nodes_.empty() ? leaves_[0].index : nodes_.back().index;
  }
  /// Copies `bytes` into `arena` with their length prefix; returns where the prefix is.
  static const std::uint8_t* append(PrefixedArena& arena, std::span<const std::uint8_t> bytes);
  void append_bytes(Worker& me, std::size_t slot, StateId id, std::vector<std::uint8_t>& out);

  TreeLayout layout_;
  std::vector<Leaf> leaves_;
  std::vector<Node> nodes_;  ///< As layout_.nodes: children before parents, the root last.
  ConcurrentArray<Parent> parents_;
  std::vector<Worker> workers_;
};

}  // namespace sortcheck::checker
