#pragma once
/// The visited set of the parallel search: like `StateStore`, full encoded states (a hash
/// collision never drops a state), dense ids in insertion order, a parent and an action
/// code per state, but safe for concurrent `insert` from several threads.
///
/// The hash table is split into shards by hash bits, each behind its own mutex; ids come
/// from one atomic counter taken under the shard's lock, so every id handed out during a
/// BFS level is at least the store's size when the level began. Each worker appends
/// bytes to its own arena, so arenas need no lock; records live in blocks reached through
/// a fixed table of atomic pointers, so appending never moves them.

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <utility>
#include <vector>

#include "checker/length_prefix.hpp"
#include "checker/state_store.hpp"

namespace sortcheck::checker {

class ConcurrentStateStore {
 public:
  /// A store fed by `workers` threads, numbered 0..workers-1.
  explicit ConcurrentStateStore(std::size_t workers);
  ~ConcurrentStateStore();
  ConcurrentStateStore(const ConcurrentStateStore&) = delete;
  ConcurrentStateStore& operator=(const ConcurrentStateStore&) = delete;

  /// Inserts `bytes` if absent, storing them in worker `worker`'s arena: at most one thread
  /// at a time may use one worker number. Returns the id and whether it was new.
  std::pair<StateId, bool> insert(std::size_t worker, std::span<const std::uint8_t> bytes,
                                  Parent parent);

  /// The state `id`, which this thread must have seen inserted (by `insert`'s answer, or
  /// after synchronizing with the inserting thread, e.g. by joining it).
  [[nodiscard]] std::span<const std::uint8_t> bytes(StateId id) const;
  [[nodiscard]] Parent parent(StateId id) const { return record(id).parent; }
  [[nodiscard]] std::size_t size() const { return next_id_.load(std::memory_order_acquire); }

  /// Bytes held by the store's own containers; call when no insert runs.
  [[nodiscard]] std::size_t memory_bytes() const;
  /// Bytes of encoded state data alone; call when no insert runs.
  [[nodiscard]] std::size_t payload_bytes() const;

 private:
  struct Record {
    const std::uint8_t* data;  // The length prefix, then the bytes.
    Parent parent;
  };
  static constexpr int record_bits = 16;
  static constexpr std::size_t records_per_block = std::size_t{1} << record_bits;
  static constexpr std::size_t record_blocks = (std::size_t{1} << 32) / records_per_block;
  static constexpr int shard_bits = 8;
  static constexpr std::size_t shards = std::size_t{1} << shard_bits;
  static constexpr std::size_t block_bytes = std::size_t{1} << 20;

  /// A slot is one word, the 32 hash bits above the shard's beside the id, so a probe
  /// touches one cache line (empty: all ones).
  struct alignas(64) Shard {
    std::mutex mutex;
    PageBuffer<std::uint64_t> table;
    std::size_t mask = 0;  ///< Slots - 1.
    std::size_t count = 0;
  };
  /// A worker's arena, on a cache line of its own.
  struct alignas(64) Arena : PrefixedArena {};

  [[nodiscard]] const Record& record(StateId id) const {
    return record_blocks_[id >> record_bits].load(
        std::memory_order_acquire)[id & (records_per_block - 1)];
  }
  void set_record(StateId id, const Record& r);
  [[nodiscard]] bool equal(StateId id, std::span<const std::uint8_t> bytes) const;
  void grow(Shard& shard);

  std::unique_ptr<Shard[]> shards_;
  std::vector<Arena> arenas_;
  std::unique_ptr<std::atomic<Record*>[]> record_blocks_;
  std::atomic<std::size_t> next_id_{0};
};

}  // namespace sortcheck::checker
