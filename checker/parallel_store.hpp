#pragma once
/// The parallel search's visited set: a `ConcurrentTreeStore` of shared parts when the
/// model splits its encoding (`HasParts`), else a `ConcurrentStateStore` of whole byte
/// strings; as `SearchStore` is for the one-thread search. Workers 0..workers-1 each use
/// their own number, from one thread at a time.

#include <cstdint>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "checker/concurrent_state_store.hpp"
#include "checker/concurrent_tree_store.hpp"
#include "checker/transition_system.hpp"

namespace sortcheck::checker {

template <StorableSystem M>
class ParallelStore {
 public:
  using State = typename M::State;

  ParallelStore(const M& model, std::size_t workers)
      : model_(model), store_(make(model, workers)), workers_(workers == 0 ? 1 : workers) {
    if constexpr (HasParts<M>)
      for (Worker& w : workers_) w.ends.resize(model.part_count());
  }

  /// Encodes `s` into `bytes` (cleared first), ready for worker's `insert`.
  void encode(std::size_t worker, const State& s, std::vector<std::uint8_t>& bytes) {
    if constexpr (HasParts<M>) {
      bytes.clear();
      model_.encode_parts(s, bytes, std::span<std::uint32_t>(workers_[worker].ends));
    } else {
      encode_state(model_, s, bytes);
    }
  }
  /// Inserts the state worker last gave to `encode`, whose bytes are `bytes`.
  std::pair<StateId, bool> insert(std::size_t worker, std::span<const std::uint8_t> bytes,
                                  Parent parent) {
    if constexpr (HasParts<M>)
      return store_.insert(worker, bytes, workers_[worker].ends, parent);
    else
      return store_.insert(worker, bytes, parent);
  }
  /// The bytes of state `id` and the state decoded into `s`: the state worker expands
  /// next. The bytes are the store's own, which this model encoded (decode_stored).
  void read_state(std::size_t worker, StateId id, std::vector<std::uint8_t>& bytes, State& s) {
    if constexpr (HasParts<M>) {
      store_.read(worker, id, bytes);
    } else {
      const auto stored = store_.bytes(id);
      bytes.assign(stored.begin(), stored.end());
    }
    decode_stored_state(model_, bytes, s);
  }
  [[nodiscard]] Parent parent(StateId id) const { return store_.parent(id); }
  [[nodiscard]] std::size_t size() const { return store_.size(); }
  /// Between two levels, with no worker running: frees what the tables' growth left.
  void reclaim() {
    if constexpr (HasParts<M>) store_.reclaim();
  }
  [[nodiscard]] std::size_t memory_bytes() const { return store_.memory_bytes(); }
  [[nodiscard]] std::size_t payload_bytes() const { return store_.payload_bytes(); }

 private:
  using Store = std::conditional_t<HasParts<M>, ConcurrentTreeStore, ConcurrentStateStore>;
  static Store make(const M& model, std::size_t workers) {
    if constexpr (HasParts<M>)
      return Store(model.part_count(), workers);
    else
      return Store(workers);
  }
  struct alignas(64) Worker {
    std::vector<std::uint32_t> ends;  ///< Where each part of worker's last encoding ends.
  };

  const M& model_;
  Store store_;
  std::vector<Worker> workers_;
};

}  // namespace sortcheck::checker
