#include "checker/state_store.hpp"

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "checker/chunked_array.hpp"
#include "checker/process_memory.hpp"
#include "checker/tree_store.hpp"

namespace sortcheck::checker {
namespace {

std::vector<std::uint8_t> key(std::uint32_t i, std::size_t len) {
  std::vector<std::uint8_t> k(len, 0xAB);
  for (std::size_t b = 0; b < 4 && b < len; ++b) k[b] = static_cast<std::uint8_t>(i >> (8 * b));
  return k;
}

TEST(ChunkedArray, SmallWhileSmallAndEveryValueKeptAcrossBlocks) {
  ChunkedArray<std::uint64_t, 10> a;  // Blocks of 1024 values; the first starts at 512.
  a.push_back(7);
  EXPECT_LT(a.memory_bytes(), 512 * sizeof(std::uint64_t) + 64);
  for (std::uint64_t i = 1; i < 5000; ++i) a.push_back(7 + 3 * i);
  ASSERT_EQ(a.size(), 5000u);
  for (std::uint64_t i = 0; i < 5000; ++i) ASSERT_EQ(a[i], 7 + 3 * i) << i;
  EXPECT_LE(a.memory_bytes(), 5 * 1024 * sizeof(std::uint64_t) + 64 * sizeof(void*));
}

TEST(StateStore, StoresFullStatesWithDenseIdsAndParents) {
  StateStore store;
  for (std::uint32_t i = 0; i < 100'000; ++i) {
    const auto [id, fresh] = store.insert(key(i, 3 + i % 9), {i == 0 ? no_state : i - 1, i % 7});
    ASSERT_TRUE(fresh);
    ASSERT_EQ(id, i);
  }
  for (std::uint32_t i = 0; i < 100'000; ++i) {
    const auto [id, fresh] = store.insert(key(i, 3 + i % 9), {});
    ASSERT_FALSE(fresh);
    ASSERT_EQ(id, i);
    const auto b = store.bytes(id);
    ASSERT_EQ(std::vector<std::uint8_t>(b.begin(), b.end()), key(i, 3 + i % 9));
    ASSERT_EQ(store.parent(id).action, i % 7);
  }
  EXPECT_EQ(store.size(), 100'000u);
}

TEST(GrowthBudget, RefusesWhatWouldPassTheLimitAndThenEverything) {
  GrowthBudget unlimited;
  EXPECT_TRUE(unlimited.allows(std::size_t{1} << 40));
  GrowthBudget budget(current_rss_bytes() + (std::size_t{64} << 20));
  EXPECT_TRUE(budget.allows(4096));
  EXPECT_FALSE(budget.allows(std::size_t{1} << 30));
  EXPECT_TRUE(budget.refused());
  EXPECT_FALSE(budget.allows(1));
}

TEST(StateStore, ARefusedDoublingKeepsEveryStateFindable) {
  // A one-byte budget refuses every doubling: the index fills to 15/16 and grows only then.
  // 15,000 states: past 3/4 of 2^14 slots, not past 15/16.
  GrowthBudget none(1);
  StateStore refused, free;
  refused.set_budget(&none);
  constexpr std::uint32_t n = 15'000;
  for (std::uint32_t i = 0; i < n; ++i) {
    const auto [id, fresh] = refused.insert(key(i, 8), {});
    ASSERT_TRUE(fresh);
    ASSERT_EQ(id, i);
    (void)free.insert(key(i, 8), {});
  }
  EXPECT_TRUE(none.refused());
  EXPECT_EQ(free.memory_bytes() - refused.memory_bytes(), (std::size_t{1} << 14) * 8);
  for (std::uint32_t i = 0; i < n; ++i) {
    const auto [id, fresh] = refused.insert(key(i, 8), {});
    ASSERT_FALSE(fresh);
    ASSERT_EQ(id, i);
  }
}

TEST(StateStore, KeysThatArePrefixesOfEachOtherAreDistinct) {
  StateStore store;
  const std::vector<std::uint8_t> a{1, 2, 3}, b{1, 2, 3, 0}, empty{};
  EXPECT_TRUE(store.insert(a, {}).second);
  EXPECT_TRUE(store.insert(b, {}).second);
  EXPECT_TRUE(store.insert(empty, {}).second);
  EXPECT_FALSE(store.insert(a, {}).second);
  EXPECT_FALSE(store.insert(empty, {}).second);
}

/// A state of `parts` parts whose part k is `value(k)` repeated `1 + k % 3` times.
struct Parted {
  std::vector<std::uint8_t> bytes;
  std::vector<std::uint32_t> ends;
};
template <class Value>
Parted parted(std::size_t parts, Value value) {
  Parted p;
  for (std::size_t k = 0; k < parts; ++k) {
    p.bytes.insert(p.bytes.end(), 1 + k % 3, value(k));
    p.ends.push_back(static_cast<std::uint32_t>(p.bytes.size()));
  }
  return p;
}

/// Every combination of a few values per part is a distinct state, rebuilt exactly, with
/// dense ids in first-insert order; parts are shared, so the store holds far fewer part bytes
/// than the states' bytes.
TEST(TreeStore, StoresEveryCombinationOfSharedPartsExactly) {
  for (const std::size_t parts : {1u, 2u, 5u, 8u}) {
    TreeStore store(parts);
    const std::uint32_t count = parts == 1 ? 4 : 4096;
    auto state = [&](std::uint32_t i) {
      return parted(parts, [&](std::size_t k) {
        return static_cast<std::uint8_t>((i >> (2 * (k % 6))) & 3);  // 4 values per part.
      });
    };
    std::size_t state_bytes = 0;
    std::map<std::string, StateId> expected;  // The first insert's id.
    for (std::uint32_t i = 0; i < count; ++i) {
      const Parted p = state(i);
      state_bytes += p.bytes.size();
      const auto [id, fresh] = store.insert(p.bytes, p.ends, {i == 0 ? no_state : i - 1, i % 5});
      const auto [it, first] = expected.try_emplace(std::string(p.bytes.begin(), p.bytes.end()),
                                                    static_cast<StateId>(expected.size()));
      ASSERT_EQ(fresh, first) << parts << " parts, state " << i;
      ASSERT_EQ(id, it->second);
    }
    ASSERT_EQ(store.size(), expected.size());
    // Each read state becomes the base of the next inserts: itself and the others are
    // still found, under their own ids.
    std::vector<std::uint8_t> out;
    for (std::uint32_t i = 0; i < count; ++i) {
      const Parted p = state(i);
      const StateId id = expected.at(std::string(p.bytes.begin(), p.bytes.end()));
      store.read(id, out);
      ASSERT_EQ(out, p.bytes) << parts << " parts, state " << id;
      ASSERT_EQ(store.insert(p.bytes, p.ends, {}), std::make_pair(id, false));
      const Parted q = state((i * 7 + 3) % count);
      const StateId other = expected.at(std::string(q.bytes.begin(), q.bytes.end()));
      ASSERT_EQ(store.insert(q.bytes, q.ends, {}), std::make_pair(other, false));
    }
    ASSERT_EQ(store.size(), expected.size());
    if (parts > 1) {
      EXPECT_LT(store.payload_bytes() * 50, state_bytes);
    }
  }
}

/// Parts are compared whole: moving bytes from one part to the next makes another state.
TEST(TreeStore, PartBoundariesAreKeptApart) {
  TreeStore store(2);
  const std::vector<std::uint8_t> bytes{1, 2, 3};
  const std::vector<std::uint32_t> at1{1, 3}, at2{2, 3}, at3{3, 3};
  EXPECT_TRUE(store.insert(bytes, at1, {}).second);
  EXPECT_TRUE(store.insert(bytes, at2, {}).second);
  EXPECT_TRUE(store.insert(bytes, at3, {}).second);
  EXPECT_FALSE(store.insert(bytes, at2, {}).second);
  std::vector<std::uint8_t> out;
  for (StateId id = 0; id < 3; ++id) {
    store.read(id, out);
    EXPECT_EQ(out, bytes);
  }
}

}  // namespace
}  // namespace sortcheck::checker
