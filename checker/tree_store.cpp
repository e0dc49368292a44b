#include "checker/tree_store.hpp"

#include <algorithm>
#include <cassert>
#include <cstring>

#include "checker/hash.hpp"

namespace sortcheck::checker {

namespace {
[[nodiscard]] std::uint64_t pair_of(StateId left, StateId right) {
  return static_cast<std::uint64_t>(right) << 32 | left;
}
[[nodiscard]] std::uint64_t hash_pair(std::uint64_t pair) {
  return mix64(pair + 0x9e3779b97f4a7c15ULL);
}
/// Whether the `n` bytes at `a` and `b` are equal; parts are short, so up to 16 bytes are
/// compared in two (overlapping) words each, without a call.
[[nodiscard]] bool same_bytes(const std::uint8_t* a, const std::uint8_t* b, std::size_t n) {
  const auto word = [](const std::uint8_t* p) {
    std::uint64_t w;
    std::memcpy(&w, p, sizeof w);
    return w;
  };
  const auto half = [](const std::uint8_t* p) {
    std::uint32_t w;
    std::memcpy(&w, p, sizeof w);
    return w;
  };
  if (n >= 8 && n <= 16) return word(a) == word(b) && word(a + n - 8) == word(b + n - 8);
  if (n >= 4 && n < 8) return half(a) == half(b) && half(a + n - 4) == half(b + n - 4);
  if (n < 4) {
    for (std::size_t i = 0; i < n; ++i)
      if (a[i] != b[i]) return false;
    return true;
  }
  return std::memcmp(a, b, n) == 0;
}
}  // namespace

std::pair<StateId, bool> TreeStore::PairTable::insert(std::uint64_t pair) {
  const auto found = index_.find_or_add(
      hash_pair(pair), pairs_.size(), [&](StateId id) { return pairs_[id] == pair; },
      [&](StateId id) { return hash_pair(pairs_[id]); });
  if (found.second) pairs_.push_back(pair);
  return found;
}

TreeStore::TreeStore(std::size_t parts) : leaves_(parts) {
  assert(parts >= 1);
  build(0, parts);
  for (Node& node : nodes_) {
    node.left_slot = slot_of(node.left);
    node.right_slot = slot_of(node.right);
  }
  ids_.resize(parts + nodes_.size());
  base_ids_.assign(ids_.size(), no_state);
  base_ends_.assign(parts, 0);
}

void TreeStore::set_budget(GrowthBudget* budget) {
  for (ByteTable& leaf : leaves_) leaf.set_budget(budget);
  for (Node& node : nodes_) node.table.set_budget(budget);
}

TreeStore::Ref TreeStore::build(std::size_t lo, std::size_t hi) {
  if (hi - lo == 1) return -static_cast<Ref>(lo) - 1;
  const std::size_t mid = lo + (hi - lo) / 2;
  const Ref left = build(lo, mid);
  const Ref right = build(mid, hi);
  nodes_.push_back({.left = left, .right = right, .left_slot = 0, .right_slot = 0, .table = {}});
  return static_cast<Ref>(nodes_.size() - 1);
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
    if (base_ids[leaf] != no_state && size == base_end - base_begin &&
        same_bytes(bytes.data() + begin, base + base_begin, size)) {
      found = {base_ids[leaf], false};
    } else {
      const auto part = bytes.subspan(begin, size);
      found = leaves_[leaf].insert(part, hash_bytes(part));
      changed = true;
    }
    ids[leaf] = found.first;
    begin = end;
    base_begin = base_end;
  }
  if (!changed) return {base_ids_.back(), false};  // The base itself.
  for (std::size_t n = 0; n < nodes_.size(); ++n) {
    Node& node = nodes_[n];
    const StateId left = ids[node.left_slot], right = ids[node.right_slot];
    if (left == base_ids[node.left_slot] && right == base_ids[node.right_slot])
      found = {base_ids[k + n], false};
    else
      found = node.table.insert(pair_of(left, right));
    ids[k + n] = found.first;
  }
  // `found` is the root's: a leaf's when there is one part, else the last node's.
  if (found.second) {
    assert(found.first == parents_.size());
    parents_.push_back(parent);
  }
  return found;
}

void TreeStore::append(Ref ref, StateId id, std::vector<std::uint8_t>& out) {
  base_ids_[slot_of(ref)] = id;
  if (ref < 0) {
    const auto leaf = static_cast<std::size_t>(-ref - 1);
    const auto b = leaves_[leaf].bytes(id);
    out.insert(out.end(), b.begin(), b.end());
    base_ends_[leaf] = static_cast<std::uint32_t>(out.size());  // Leaves come in order.
    return;
  }
  const Node& node = nodes_[static_cast<std::size_t>(ref)];
  const std::uint64_t pair = node.table.pair(id);
  append(node.left, static_cast<StateId>(pair), out);
  append(node.right, static_cast<StateId>(pair >> 32), out);
}

void TreeStore::read(StateId id, std::vector<std::uint8_t>& out) {
  assert(id < size());
  out.clear();
  append(nodes_.empty() ? Ref{-1} : static_cast<Ref>(nodes_.size() - 1), id, out);
  base_bytes_ = out;
}

std::size_t TreeStore::memory_bytes() const {
  std::size_t bytes = parents_.memory_bytes() + ids_.capacity() * sizeof(StateId);
  for (const ByteTable& t : leaves_) bytes += t.memory_bytes();
  for (const Node& n : nodes_) bytes += n.table.memory_bytes();
  return bytes;
}

std::size_t TreeStore::payload_bytes() const {
  std::size_t bytes = 0;
  for (const ByteTable& t : leaves_) bytes += t.payload_bytes();
  return bytes;
}

}  // namespace sortcheck::checker
