#pragma once
/// The sequential explorer's visited set: a `TreeStore` of shared parts when the model
/// splits its encoding (`HasParts`), else a `StateStore` of whole byte strings. Either way
/// full states, dense ids in insertion order and a parent per state.

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "checker/state_store.hpp"
#include "checker/transition_system.hpp"
#include "checker/tree_store.hpp"

namespace sortcheck::checker {

template <StorableSystem M>
class SearchStore {
 public:
  explicit SearchStore(const M& model) : model_(model), store_(make(model)) {
    if constexpr (HasParts<M>) ends_.resize(model.part_count());
  }

  /// Encodes `s` into `bytes` (cleared first), ready for `insert`.
  void encode(const typename M::State& s, std::vector<std::uint8_t>& bytes) {
    if constexpr (HasParts<M>) {
      bytes.clear();
      model_.encode_parts(s, bytes, std::span<std::uint32_t>(ends_));
    } else {
      encode_state(model_, s, bytes);
    }
  }
  /// Inserts the state last given to `encode`, whose bytes are `bytes`.
  std::pair<StateId, bool> insert(std::span<const std::uint8_t> bytes, Parent parent) {
    if constexpr (HasParts<M>)
      return store_.insert(bytes, ends_, parent);
    else
      return store_.insert(bytes, parent);
  }

  /// The bytes of state `id`; the state expanded next (its successors are inserted next).
  void read(StateId id, std::vector<std::uint8_t>& out) { store_.read(id, out); }
  /// `read`, then the state decoded into `s`. The bytes are the store's own, which this
  /// model encoded: a model's `decode_stored` may skip the checks that bytes from elsewhere
  /// (a checkpoint, through decode_state) need.
  void read_state(StateId id, std::vector<std::uint8_t>& bytes, typename M::State& s) {
    store_.read(id, bytes);
    decode_stored_state(model_, bytes, s);
  }
  [[nodiscard]] Parent parent(StateId id) const { return store_.parent(id); }
  [[nodiscard]] std::size_t size() const { return store_.size(); }
  [[nodiscard]] std::size_t memory_bytes() const { return store_.memory_bytes(); }
  [[nodiscard]] std::size_t payload_bytes() const { return store_.payload_bytes(); }
  /// The budget the store's index doublings ask (GrowthBudget); must outlive the store.
  void set_budget(GrowthBudget* budget) { store_.set_budget(budget); }

 private:
  using Store = std::conditional_t<HasParts<M>, TreeStore, StateStore>;
  static Store make(const M& model) {
    if constexpr (HasParts<M>)
      return TreeStore(model.part_count());
    else
      return StateStore();
  }

  const M& model_;
  Store store_;
  std::vector<std::uint32_t> ends_;  ///< Where each part of the last encoding ends.
};

}  // namespace sortcheck::checker
