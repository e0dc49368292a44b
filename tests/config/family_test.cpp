/// config::FamilyScenarios: a family's scenarios made from their indices, in the order and
/// with the names of the list scenarios_of used to build, for families of any size.

#include "config/family.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace {

namespace fs = std::filesystem;
using sortcheck::config::Family;
using sortcheck::config::FamilyScenarios;
using sortcheck::model::Scenario;

/// The list scenarios_of built before it was lazy (b311a8a), kept as the reference: every
/// k-subset of the free cells with every n_i, listed, then stably sorted by objects and
/// total of n_i.
[[nodiscard]] std::vector<Scenario> eager(const Family& f) {
  std::vector<sortcheck::model::Cell> free;
  for (int y = 0; y < f.layout.height; ++y)
    for (int x = 0; x < f.layout.width; ++x)
      if (sortcheck::model::Cell{x, y} != f.to) free.push_back({x, y});
  struct Keyed {
    int objects, total;
    std::size_t order;
    Scenario s;
  };
  std::vector<Keyed> all;
  for (const int k : f.object_counts) {
    std::vector<bool> pick(free.size(), false);
    std::fill(pick.begin(), pick.begin() + k, true);
    do {
      std::vector<std::size_t> at;
      for (std::size_t i = 0; i < free.size(); ++i)
        if (pick[i]) at.push_back(i);
      std::vector<int> need(static_cast<std::size_t>(k), f.need_min);
      for (;;) {
        Scenario s = f.layout;
        for (std::size_t i = 0; i < at.size(); ++i)
          s.objects.push_back({free[at[i]], f.to, need[i]});
        s.name = f.name + "-" + std::to_string(all.size() + 1);
        all.push_back({k, std::accumulate(need.begin(), need.end(), 0), all.size(), std::move(s)});
        int i = k - 1;
        while (i >= 0 && need[i] == f.need_max) need[i--] = f.need_min;
        if (i < 0) break;
        ++need[i];
      }
    } while (std::prev_permutation(pick.begin(), pick.end()));
  }
  std::stable_sort(all.begin(), all.end(), [](const Keyed& a, const Keyed& b) {
    return std::tie(a.objects, a.total, a.order) < std::tie(b.objects, b.total, b.order);
  });
  std::vector<Scenario> out;
  for (auto& k : all) out.push_back(std::move(k.s));
  return out;
}

/// Objects as (x, y, n_i) triples.
[[nodiscard]] std::vector<std::array<int, 3>> placements(const Scenario& s) {
  std::vector<std::array<int, 3>> out;
  for (const auto& o : s.objects) out.push_back({o.at.x, o.at.y, o.agents});
  return out;
}

/// Where a scenario is in the family's order: objects, total of n_i, cells (row by row),
/// then the n_i.
[[nodiscard]] auto order_key(const Scenario& s) {
  int total = 0;
  std::vector<int> cells, need;
  for (const auto& o : s.objects) {
    total += o.agents;
    cells.push_back(o.at.y * s.width + o.at.x);
    need.push_back(o.agents);
  }
  return std::tuple(s.objects.size(), total, cells, need);
}

void expect_same(const std::vector<Scenario>& expected, const FamilyScenarios& lazy,
                 const std::string& what) {
  ASSERT_EQ(lazy.size(), expected.size()) << what;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const Scenario s = lazy[i];
    ASSERT_EQ(s.name, expected[i].name) << what << " at " << i;
    ASSERT_EQ(placements(s), placements(expected[i])) << what << " at " << i;
    for (const auto& o : s.objects) ASSERT_EQ(o.to, expected[i].objects[0].to) << what;
    ASSERT_EQ(s.subareas, expected[i].subareas) << what;
  }
  EXPECT_THROW((void)lazy[expected.size()], std::out_of_range) << what;
}

/// The family of a family file's text, by way of a temporary file.
[[nodiscard]] Family family_of(const std::string& name, const std::string& text) {
  const fs::path file = fs::temp_directory_path() / ("sortcheck-family-test-" + name + ".toml");
  std::ofstream(file, std::ios::binary) << text;
  Family f = sortcheck::config::load_family(file.string());
  fs::remove(file);
  return f;
}

TEST(FamilyScenarios, EveryExampleFamilyIsTheEagerList) {
  int families = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(SORTCHECK_EXAMPLES_DIR) / "families")) {
    const Family f = sortcheck::config::load_family(entry.path().string());
    const auto expected = eager(f);
    expect_same(expected, FamilyScenarios(f), entry.path().filename().string());
    const auto listed = sortcheck::config::scenarios_of(f);
    ASSERT_EQ(listed.size(), expected.size());
    for (std::size_t i = 0; i < listed.size(); ++i)
      ASSERT_EQ(placements(listed[i]), placements(expected[i])) << entry.path() << " at " << i;
    ++families;
  }
  EXPECT_GE(families, 2);
}

TEST(FamilyScenarios, FamiliesOfEveryShapeAreTheEagerList) {
  // Areas, destinations, counts in any listed order (names follow it) and ranges of n_i.
  struct Shape {
    int width, height;
    sortcheck::model::Cell to;
    std::vector<int> counts;
    int need_min, need_max;
  };
  for (const Shape& shape : std::vector<Shape>{{4, 2, {0, 1}, {2, 3}, 1, 4},
                                               {4, 2, {2, 0}, {3, 2}, 1, 3},
                                               {3, 3, {1, 1}, {1, 3, 2}, 2, 4},
                                               {1, 6, {0, 5}, {4}, 1, 1},
                                               {5, 1, {0, 0}, {1}, 3, 3},
                                               {2, 2, {1, 1}, {3, 1}, 1, 2},
                                               {4, 3, {3, 2}, {5, 4}, 1, 2}}) {
    Family f;
    f.name = "shape";
    f.layout.width = shape.width;
    f.layout.height = shape.height;
    f.layout.subareas = {{0, 0, shape.width - 1, shape.height - 1}};
    f.to = shape.to;
    f.object_counts = shape.counts;
    f.need_min = shape.need_min;
    f.need_max = shape.need_max;
    const auto expected = eager(f);
    EXPECT_EQ(sortcheck::config::family_size(f), expected.size());
    expect_same(expected, FamilyScenarios(f),
                std::to_string(shape.width) + "x" + std::to_string(shape.height));
  }
}

/// tests/data/quadrants-10x10.toml: the 305 M family.
[[nodiscard]] std::string ten_by_ten() {
  std::ifstream in(std::string(SORTCHECK_TEST_DATA_DIR) + "/quadrants-10x10.toml");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(FamilyScenarios, A305MillionFamilyIsCountedAndReachedByIndex) {
  const Family f = family_of("ten-by-ten", ten_by_ten());
  const FamilyScenarios all(f);
  // C(99, 4) placements on the 99 free cells, times 3^4 values of the n_i.
  constexpr std::uint64_t placements_of_four = 3'764'376, size = placements_of_four * 81;
  ASSERT_EQ(size, 304'914'456u);
  EXPECT_EQ(sortcheck::config::family_size(f), size);
  EXPECT_EQ(all.size(), size);
  using P = std::vector<std::array<int, 3>>;
  // Smallest first: four objects needing one agent each, on the first cells.
  EXPECT_EQ(placements(all[0]), (P{{0, 0, 1}, {1, 0, 1}, {2, 0, 1}, {3, 0, 1}}));
  EXPECT_EQ(placements(all[1]), (P{{0, 0, 1}, {1, 0, 1}, {2, 0, 1}, {4, 0, 1}}));
  EXPECT_EQ(placements(all[95]), (P{{0, 0, 1}, {1, 0, 1}, {2, 0, 1}, {9, 9, 1}}));
  EXPECT_EQ(placements(all[96]), (P{{0, 0, 1}, {1, 0, 1}, {3, 0, 1}, {4, 0, 1}}));
  EXPECT_EQ(all[0].name, "quadrants-10x10-1");
  // Past the placements with total 4, the first with total 5: the last n_i is 2.
  EXPECT_EQ(placements(all[placements_of_four - 1]),
            (P{{6, 9, 1}, {7, 9, 1}, {8, 9, 1}, {9, 9, 1}}));
  EXPECT_EQ(placements(all[placements_of_four]), (P{{0, 0, 1}, {1, 0, 1}, {2, 0, 1}, {3, 0, 2}}));
  EXPECT_EQ(all[placements_of_four].name, "quadrants-10x10-2");  // Listed second.
  EXPECT_EQ(placements(all[placements_of_four + 1]),
            (P{{0, 0, 1}, {1, 0, 1}, {2, 0, 2}, {3, 0, 1}}));
  // Largest last: the last cells (the destination (0,9) skipped), three agents each.
  EXPECT_EQ(placements(all[size - 1]), (P{{6, 9, 3}, {7, 9, 3}, {8, 9, 3}, {9, 9, 3}}));
  EXPECT_EQ(placements(all[size - 2]), (P{{5, 9, 3}, {7, 9, 3}, {8, 9, 3}, {9, 9, 3}}));
  EXPECT_EQ(all[size - 1].name, "quadrants-10x10-304914456");
  EXPECT_THROW((void)all[size], std::out_of_range);

  // Strictly increasing in the family's order at the ends, across every block of a total
  // of n_i and at spread-out places: each is a scenario of the family, and none repeats.
  std::vector<std::uint64_t> from{0, size - 200};
  std::uint64_t block = 0;
  for (const std::uint64_t ways : {1, 4, 10, 16, 19, 16, 10, 4}) {  // Totals 4 to 11.
    block += placements_of_four * ways;
    from.push_back(block - 100);
  }
  for (std::uint64_t i = 1; i < 500; ++i) from.push_back(size / 500 * i + i * 7919 % 1000);
  for (const std::uint64_t start : from) {
    auto previous = order_key(all[start]);
    for (std::uint64_t i = start + 1; i < std::min(start + 200, size); ++i) {
      const Scenario s = all[i];
      ASSERT_EQ(s.objects.size(), 4u);
      for (const auto& o : s.objects) {
        ASSERT_NE(o.at, f.to) << i;
        ASSERT_GE(o.agents, 1) << i;
        ASSERT_LE(o.agents, 3) << i;
      }
      auto key = order_key(s);
      ASSERT_LT(previous, key) << "at " << i;
      previous = std::move(key);
    }
  }
}

TEST(FamilyScenarios, AFamilyPastTwoToTheSixtyFourIsReachedByIndexToo) {
  // C(999999, 8) placements: none counts them in 64 bits, yet each index below 2^64 is one.
  const std::string layout = R"(name = "big"
[area]
width = 1000
height = 1000
[[agent]]
subarea = [0, 0, 999, 999]
[family]
agents_needed = [1, 1]
to = [0, 0]
)";
  const Family f = family_of("past-64", layout + "objects = [8]\n");
  const FamilyScenarios all(f);
  EXPECT_EQ(all.size(), std::nullopt);
  // Free cell i is (i + 1) % 1000, (i + 1) / 1000: (0,0) is the destination.
  auto cells = [](const Scenario& s) {
    std::vector<int> out;
    for (const auto& o : s.objects) out.push_back(o.at.y * 1000 + o.at.x - 1);
    return out;
  };
  EXPECT_EQ(cells(all[0]), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(cells(all[1]), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 8}));
  // The C(999994, 3) placements starting 0..4, then the first starting 0..3, 5.
  constexpr std::uint64_t n = 999'994, starting_with_4 = n * (n - 1) / 2 * (n - 2) / 3;
  EXPECT_EQ(cells(all[starting_with_4 - 1]),
            (std::vector<int>{0, 1, 2, 3, 4, 999'996, 999'997, 999'998}));
  EXPECT_EQ(cells(all[starting_with_4]), (std::vector<int>{0, 1, 2, 3, 5, 6, 7, 8}));
  EXPECT_EQ(all[starting_with_4].name, "big-" + std::to_string(starting_with_4 + 1));
  // Then C(999993, 3) starting 0..3, 5, and the first starting 0..3, 6.
  constexpr std::uint64_t starting_with_5 = (n - 1) * (n - 2) / 2 * (n - 3) / 3;
  EXPECT_EQ(cells(all[starting_with_4 + starting_with_5 - 1]),
            (std::vector<int>{0, 1, 2, 3, 5, 999'996, 999'997, 999'998}));
  EXPECT_EQ(cells(all[starting_with_4 + starting_with_5]),
            (std::vector<int>{0, 1, 2, 3, 6, 7, 8, 9}));
  constexpr auto last = std::numeric_limits<std::uint64_t>::max();
  EXPECT_LT(order_key(all[last - 1]), order_key(all[last]));
  EXPECT_LT(order_key(all[starting_with_4]), order_key(all[last - 1]));
  EXPECT_THROW((void)sortcheck::config::scenarios_of(f), std::length_error);

  // Listed after the eight objects, one object's scenarios come first but have no number
  // FAMILY-N in 64 bits: named by their place in the order.
  const Family late = family_of("past-64-late", layout + "objects = [8, 1]\n");
  const Scenario first = FamilyScenarios(late)[0];
  EXPECT_EQ(cells(first), std::vector<int>{0});
  EXPECT_EQ(first.name, "big-sorted-1");
}

}  // namespace
