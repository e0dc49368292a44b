#include "checker/tree_store.hpp"

#include <algorithm>
#include <cassert>
#include <cstring>

#include "checker/hash.hpp"

namespace sortcheck::checker {

using tree_detail::hash_pair, tree_detail::pair_of, tree_detail::same_as_base;

std::pair<StateId, bool> TreeStore::PairTable::insert(std::uint64_t pair) {
  const std::uint64_t h = hash_pair(pair);
  if (const StateId id = recent_.find(pair, h); id != no_state) return {id, false};
  const auto found = index_.find_or_add(
      h, pairs_.size(), [&](StateId id) { return pairs_[id] == pair; },
      [&](StateId id) { return hash_pair(pairs_[id]); });
  if (found.second) pairs_.push_back(pair);
  recent_.remember(pair, h, found.first);
  return found;
}

TreeLayout::TreeLayout(std::size_t leaves) : parts(leaves) {
  assert(parts >= 1);
  // Builds the subtree over leaves [lo, hi) and returns its slot; nodes are numbered from
  // `parts` on, after their children.
  const auto build = [&](const auto& self, std::size_t lo, std::size_t hi) -> std::size_t {
    if (hi - lo == 1) return lo;
    const std::size_t mid = lo + (hi - lo) / 2;
    const std::size_t left = self(self, lo, mid);
    const std::size_t right = self(self, mid, hi);
    nodes.emplace_back(left, right);
    return parts + nodes.size() - 1;
  };
  build(build, 0, parts);
}

TreeStore::TreeStore(std::size_t parts)
    : layout_(parts), leaves_(parts), nodes_(layout_.nodes.size()) {
  ids_.resize(layout_.slots());
  base_ids_.assign(ids_.size(), no_state);
  base_ends_.assign(parts, 0);
}

void TreeStore::set_budget(GrowthBudget* budget) {
  for (ByteTable& leaf : leaves_) leaf.set_budget(budget);
  for (PairTable& node : nodes_) node.set_budget(budget);
}

std::pair<StateId, bool> TreeStore::insert(std::span<const std::uint8_t> bytes,
                                           std::span<const std::uint32_t> part_ends,
                                           Parent parent) {
  assert(part_ends.size() == leaves_.size() && part_ends.back() == bytes.size());
  const std::size_t k = leaves_.size();
  StateId* const ids = ids_.data();
  const StateId* const base_ids = base_ids_.data();
  const std::uint8_t* const base = base_bytes_.data();
  std::pair<StateId, bool> found{};
  bool changed = false;  // Some part differs from the base's.
  std::uint32_t begin = 0, base_begin = 0;
  for (std::size_t leaf = 0; leaf < k; ++leaf) {
    const std::uint32_t end = part_ends[leaf], base_end = base_ends_[leaf];
    const std::uint32_t size = end - begin;
    const auto part = bytes.subspan(begin, size);
    if (same_as_base(base_ids[leaf], part, base + base_begin, base_end - base_begin)) {
      found = {base_ids[leaf], false};
    } else {
      found = leaves_[leaf].insert(part, hash_bytes(part));
      changed = true;
    }
    ids[leaf] = found.first;
    begin = end;
    base_begin = base_end;
  }
  if (!changed) return {base_ids_.back(), false};  // The base itself.
  for (std::size_t n = 0; n < nodes_.size(); ++n) {
    const auto [left_slot, right_slot] = layout_.nodes[n];
    const StateId left = ids[left_slot], right = ids[right_slot];
    if (left == base_ids[left_slot] && right == base_ids[right_slot])
      found = {base_ids[k + n], false};
    else
      found = nodes_[n].insert(pair_of(left, right));
    ids[k + n] = found.first;
  }
  // `found` is the root's: a leaf's when there is one part, else the last node's.
  if (found.second) {
    assert(found.first == parents_.size());
    parents_.push_back(parent);
  }
  return found;
}

void TreeStore::append(std::size_t slot, StateId id, std::vector<std::uint8_t>& out) {
  base_ids_[slot] = id;
  if (slot < layout_.parts) {
    const auto b = leaves_[slot].bytes(id);
    out.insert(out.end(), b.begin(), b.end());
    base_ends_[slot] = static_cast<std::uint32_t>(out.size());  // Leaves come in order.
    return;
  }
  const auto [left, right] = layout_.nodes[slot - layout_.parts];
  const std::uint64_t pair = nodes_[slot - layout_.parts].pair(id);
  append(left, static_cast<StateId>(pair), out);
  append(right, static_cast<StateId>(pair >> 32), out);
}

void TreeStore::read(StateId id, std::vector<std::uint8_t>& out) {
  assert(id < size());
  out.clear();
  append(layout_.root(), id, out);
  base_bytes_ = out;
}

std::size_t TreeStore::memory_bytes() const {
  std::size_t bytes = parents_.memory_bytes() + ids_.capacity() * sizeof(StateId);
  for (const ByteTable& t : leaves_) bytes += t.memory_bytes();
  for (const PairTable& n : nodes_) bytes += n.memory_bytes();
  return bytes;
}

std::size_t TreeStore::payload_bytes() const {
  std::size_t bytes = 0;
  for (const ByteTable& t : leaves_) bytes += t.payload_bytes();
  return bytes;
}

}  // namespace sortcheck::checker
