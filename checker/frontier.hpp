#pragma once
/// The one-thread search's frontier (checker/explorer.hpp), and how a checkpoint keeps it.

#include <cassert>
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "checker/checkpoint.hpp"
#include "checker/options.hpp"
#include "checker/state_store.hpp"

namespace sortcheck::checker::detail {

/// The frontier. DFS keeps a stack of (id, depth). BFS needs no storage: the store hands
/// out ids in discovery order, so the FIFO is the id range [head, pushed), and depths are
/// kept as the first id of each level.
class Frontier {
 public:
  explicit Frontier(SearchOrder order) : order_(order) {}
  void push(StateId id, std::uint32_t depth) {
    if (order_ == SearchOrder::Dfs) {
      stack_.push_back({id, depth});
      return;
    }
    assert(id == pushed_ && "BFS pushes every new id, in order");
    if (levels_.empty() || levels_.back().second != depth) levels_.push_back({id, depth});
    ++pushed_;
  }
  [[nodiscard]] bool empty() const { return size() == 0; }
  [[nodiscard]] std::size_t size() const {
    return order_ == SearchOrder::Dfs ? stack_.size() : pushed_ - head_;
  }
  /// The frontier as a checkpoint keeps it.
  void save(CheckpointWriter& w) const {
    w.number(head_);
    w.number(pushed_);
    w.number(level_);
    for (const auto* list : {&levels_, &stack_}) {
      w.number(list->size());
      for (const auto& [id, depth] : *list) {
        w.number(id);
        w.number(depth);
      }
    }
  }
  /// What a restored frontier implies for the rest of the checkpoint.
  struct Restored {
    std::vector<bool> expanded;   ///< By id: popped, so expanded, before the checkpoint.
    std::uint32_t max_depth = 0;  ///< The deepest expanded state's depth (0 if none).
    /// BFS: the depth being expanded and the first id of the level after it.
    std::optional<std::pair<std::uint32_t, StateId>> level;
  };
  /// Restores what save() wrote for a store whose state v is `depths[v]` actions from an
  /// initial state, checking it against them (r.fail() otherwise): a checkpoint is written
  /// between two expansions with every stored state pushed and the frontier not empty.
  /// BFS: ids [head, pushed) with pushed the store's size, levels from {0, 0} on, one depth
  /// more each, each id at its level's depth, `level_` the level of id head - 1. DFS: a stack
  /// of distinct ids at their depths.
  Restored restore(CheckpointReader& r, std::span<const std::uint32_t> depths) {
    const std::uint64_t n = depths.size();
    head_ = static_cast<StateId>(r.number_below(n + 1, "the frontier's head"));
    pushed_ = static_cast<StateId>(r.number_below(n + 1, "the frontier's end"));
    level_ = r.number_below(n + 1, "the frontier's level");
    for (auto* list : {&levels_, &stack_}) {
      list->resize(r.count_below(n + 1, 2, "the frontier's length"));
      for (auto& [id, depth] : *list) {
        id = static_cast<StateId>(r.number_below(n, "a frontier state"));
        depth = static_cast<std::uint32_t>(r.number_below(std::uint64_t{1} << 32, "a depth"));
        if (depth != depths[id]) r.fail("a frontier depth differs from its state's");
      }
    }
    Restored out{.expanded = std::vector<bool>(n, order_ == SearchOrder::Dfs)};
    if (order_ == SearchOrder::Dfs) {
      if (head_ != 0 || pushed_ != 0 || level_ != 0 || !levels_.empty())
        r.fail("a breadth-first frontier in a depth-first search");
      if (stack_.empty()) r.fail("an empty frontier");
      for (const auto& [id, depth] : stack_) {
        if (!out.expanded[id]) r.fail("a state twice on the frontier");
        out.expanded[id] = false;
      }
    } else {
      if (!stack_.empty()) r.fail("a depth-first frontier in a breadth-first search");
      if (pushed_ != n) r.fail("the frontier's end is not the number of states");
      if (head_ >= pushed_) r.fail("an empty frontier");
      if (levels_.empty() || levels_.front() != std::pair<StateId, std::uint32_t>{0, 0})
        r.fail("the first level is not the initial states'");
      for (std::size_t l = 1; l < levels_.size(); ++l)
        if (levels_[l].first <= levels_[l - 1].first ||
            levels_[l].second != levels_[l - 1].second + 1)
          r.fail("levels out of order");
      for (std::size_t l = 0; l < levels_.size(); ++l) {
        const StateId last = l + 1 < levels_.size() ? levels_[l + 1].first : pushed_;
        for (StateId v = levels_[l].first; v < last; ++v)
          if (depths[v] != levels_[l].second) r.fail("a state outside its level");
      }
      std::size_t level = 0;
      if (head_ > 0)
        while (level + 1 < levels_.size() && levels_[level + 1].first <= head_ - 1) ++level;
      if (level_ != level) r.fail("the frontier's level is not its head's");
      for (StateId v = 0; v < head_; ++v) out.expanded[v] = true;
      out.level = {levels_[level].second,
                   level + 1 < levels_.size() ? levels_[level + 1].first : pushed_};
    }
    for (StateId v = 0; v < n; ++v)
      if (out.expanded[v]) out.max_depth = std::max(out.max_depth, depths[v]);
    return out;
  }
  std::pair<StateId, std::uint32_t> pop() {
    if (order_ == SearchOrder::Dfs) {
      auto top = stack_.back();
      stack_.pop_back();
      return top;
    }
    const StateId id = head_++;
    while (level_ + 1 < levels_.size() && levels_[level_ + 1].first <= id) ++level_;
    return {id, levels_[level_].second};
  }

 private:
  SearchOrder order_;
  std::vector<std::pair<StateId, std::uint32_t>> stack_, levels_;
  StateId head_ = 0, pushed_ = 0;
  std::size_t level_ = 0;
};

}  // namespace sortcheck::checker::detail
