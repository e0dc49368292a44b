#include "checker/state_store.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace sortcheck::checker {
namespace {

std::vector<std::uint8_t> key(std::uint32_t i, std::size_t len) {
  std::vector<std::uint8_t> k(len, 0xAB);
  for (std::size_t b = 0; b < 4 && b < len; ++b) k[b] = static_cast<std::uint8_t>(i >> (8 * b));
  return k;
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

TEST(StateStore, KeysThatArePrefixesOfEachOtherAreDistinct) {
  StateStore store;
  const std::vector<std::uint8_t> a{1, 2, 3}, b{1, 2, 3, 0}, empty{};
  EXPECT_TRUE(store.insert(a, {}).second);
  EXPECT_TRUE(store.insert(b, {}).second);
  EXPECT_TRUE(store.insert(empty, {}).second);
  EXPECT_FALSE(store.insert(a, {}).second);
  EXPECT_FALSE(store.insert(empty, {}).second);
}

}  // namespace
}  // namespace sortcheck::checker
