/// Checkpoints: a search stopped and resumed reaches the verdict and counts of one that was
/// not, under both orders, with termination's edges; a checkpoint of another search, or a
/// damaged one (any byte changed, or one consistent with its checksum but not with itself),
/// is refused; a checkpoint that cannot be written is a warning, and the search goes on.
#include "checker/checkpoint.hpp"

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "checker/explorer.hpp"
#include "tests/checker/toy_systems.hpp"

namespace sortcheck::checker {
namespace {

using testing::Counters;

/// Asks for a stop (as SIGINT would) at its 500th call: the search stops between two
/// expansions and saves its checkpoint.
int calls = 0;
bool stop_at_500(const Counters&, const Counters::State&) {
  if (++calls == 500) request_stop();
  return true;
}

[[nodiscard]] std::string path(const char* name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

TEST(Checkpoint, AStoppedSearchResumedReachesTheUninterruptedVerdictAndCounts) {
  for (const bool wrap : {false, true}) {  // Termination holds; else a livelock.
    for (const SearchOrder order : {SearchOrder::Bfs, SearchOrder::Dfs}) {
      const Counters counters{.k = 3, .n = 14, .wrap = wrap};
      const std::array stopping{
          Property<Counters>{"stop", "test", Expectation::Always, &stop_at_500},
          Property<Counters>{"terminates", "test", Expectation::Terminates, nullptr}};
      const std::array plain{stopping[1]};
      const auto whole =
          explore(counters, std::span<const Property<Counters>>(plain), {.order = order});
      calls = 0;
      const std::string file = path("sortcheck-checkpoint-test.bin");
      const auto first = explore(counters, std::span<const Property<Counters>>(stopping),
                                 {.order = order, .checkpoint = file, .fingerprint = "toy"});
      clear_interrupt();
      ASSERT_EQ(first.verdict, Verdict::Incomplete);
      ASSERT_EQ(first.stop, Stop::Interrupted);
      ASSERT_LT(first.stats.states, whole.stats.states);
      const auto resumed = explore(counters, std::span<const Property<Counters>>(plain),
                                   {.order = order, .resume = file, .fingerprint = "toy"});
      EXPECT_EQ(resumed.verdict, whole.verdict) << wrap;
      EXPECT_EQ(resumed.stats.states, whole.stats.states) << wrap;
      EXPECT_EQ(resumed.stats.transitions, whole.stats.transitions) << wrap;
      EXPECT_EQ(resumed.stats.depth, whole.stats.depth) << wrap;
      EXPECT_EQ(resumed.path, whole.path) << wrap;
      EXPECT_EQ(resumed.end_path, whole.end_path) << wrap;
      std::filesystem::remove(file);
    }
  }
}

TEST(Checkpoint, AnotherSearchsOrADamagedCheckpointIsRefused) {
  const Counters counters{.k = 2, .n = 30};
  calls = 0;
  const std::array stopping{Property<Counters>{"stop", "test", Expectation::Always, &stop_at_500}};
  const std::string file = path("sortcheck-checkpoint-other.bin");
  (void)explore(counters, std::span<const Property<Counters>>(stopping),
                {.checkpoint = file, .fingerprint = "mine"});
  clear_interrupt();
  const std::span<const Property<Counters>> none;
  EXPECT_THROW((void)explore(counters, none, {.resume = file, .fingerprint = "another"}),
               CheckpointError);
  std::filesystem::resize_file(file, std::filesystem::file_size(file) / 2);
  EXPECT_THROW((void)explore(counters, none, {.resume = file, .fingerprint = "mine"}),
               CheckpointError);
  std::ofstream(file) << "not a checkpoint";
  EXPECT_THROW((void)explore(counters, none, {.resume = file, .fingerprint = "mine"}),
               CheckpointError);
  std::filesystem::remove(file);
}

/// The bytes of `file`.
[[nodiscard]] std::vector<std::uint8_t> read_bytes(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Writes `bytes` to `file`; with `reseal`, its last 8 bytes made the checksum of the rest
/// again, as a file consistent with its checksum but edited would be.
void write_bytes(const std::string& file, std::vector<std::uint8_t> bytes, bool reseal = false) {
  if (reseal && bytes.size() >= 8) {
    Checksum sum;
    sum.update(std::span(bytes.data(), bytes.size() - 8));
    std::uint64_t v = sum.digest();
    for (std::size_t i = bytes.size() - 8; i < bytes.size(); ++i, v >>= 8)
      bytes[i] = static_cast<std::uint8_t>(v & 0xFF);
  }
  std::ofstream(file, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

/// A checkpoint of the counters k = 3, n = 8 (512 states, with termination's edges), stopped
/// at the 200th state examined; and the uninterrupted search's result.
struct Stopped {
  std::string file;
  CheckResult whole;
};
int stop_calls = 0;
bool stop_at_200(const Counters&, const Counters::State&) {
  if (++stop_calls == 200) request_stop();
  return true;
}
const Counters small{.k = 3, .n = 8};
const std::array small_stopping{
    Property<Counters>{"stop", "test", Expectation::Always, &stop_at_200},
    Property<Counters>{"terminates", "test", Expectation::Terminates, nullptr}};
const std::span<const Property<Counters>> small_plain(small_stopping.data() + 1, 1);
[[nodiscard]] Stopped stopped(SearchOrder order, const char* name) {
  Stopped out{.file = path(name), .whole = explore(small, small_plain, {.order = order})};
  stop_calls = 0;
  const auto first = explore(small, std::span<const Property<Counters>>(small_stopping),
                             {.order = order, .checkpoint = out.file, .fingerprint = "toy"});
  clear_interrupt();
  EXPECT_EQ(first.stop, Stop::Interrupted);
  return out;
}
/// Resumes `file`: its result, or nothing if the checkpoint is refused.
[[nodiscard]] std::optional<CheckResult> resume(const std::string& file, SearchOrder order) {
  try {
    return explore(small, small_plain, {.order = order, .resume = file, .fingerprint = "toy"});
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    return std::nullopt;
  }
}
[[nodiscard]] bool same(const CheckResult& a, const CheckResult& b) {
  return a.verdict == b.verdict && a.stop == b.stop && a.stats.states == b.stats.states &&
         a.stats.transitions == b.stats.transitions && a.stats.depth == b.stats.depth &&
         a.path == b.path && a.end_path == b.end_path;
}

TEST(Checkpoint, EverySingleByteChangedIsRefusedOrResumesToTheUninterruptedResult) {
  for (const SearchOrder order : {SearchOrder::Bfs, SearchOrder::Dfs}) {
    const Stopped c = stopped(order, "sortcheck-checkpoint-flips.bin");
    const std::vector<std::uint8_t> good = read_bytes(c.file);
    ASSERT_GT(good.size(), 1000u);
    const auto resumed = resume(c.file, order);
    ASSERT_TRUE(resumed && same(*resumed, c.whole)) << "the undamaged checkpoint";
    const std::string damaged = c.file + ".damaged";
    std::size_t refused = 0;
    constexpr std::size_t positions = 400;  // Spread from the first byte to the last.
    for (std::size_t k = 0; k < positions; ++k) {
      const std::size_t i = k * (good.size() - 1) / (positions - 1);
      std::vector<std::uint8_t> bytes = good;  // One bit of byte i flipped.
      bytes[i] ^= static_cast<std::uint8_t>(1u << (i % 8));
      write_bytes(damaged, bytes);
      const auto r = resume(damaged, order);
      if (!r) ++refused;
      EXPECT_TRUE(!r || same(*r, c.whole))
          << "byte " << i << " of " << good.size() << ": " << verdict_name(r->verdict) << " "
          << stop_name(r->stop) << " " << r->detail << ", " << r->stats.states << " states";
    }
    EXPECT_EQ(refused, positions);  // The checksum sees every one.
    std::filesystem::remove(c.file);
    std::filesystem::remove(damaged);
  }
}

TEST(Checkpoint, ACheckpointEditedWithItsChecksumMadeAgainNeverCrashesTheSearch) {
  // Past the checksum, the checks of the contents: a resumed search never reads past its
  // store or its frontier, and never ends on an internal error.
  for (const SearchOrder order : {SearchOrder::Bfs, SearchOrder::Dfs}) {
    const Stopped c = stopped(order, "sortcheck-checkpoint-resealed.bin");
    const std::vector<std::uint8_t> good = read_bytes(c.file);
    const std::string damaged = c.file + ".damaged";
    std::size_t refused = 0, positions = 0;
    for (std::size_t i = 0; i + 8 < good.size(); i += 5, ++positions) {
      std::vector<std::uint8_t> bytes = good;
      bytes[i] ^= static_cast<std::uint8_t>(1u << (i % 8));
      write_bytes(damaged, bytes, true);
      const auto r = resume(damaged, order);
      if (!r) {
        ++refused;
        continue;
      }
      EXPECT_FALSE(ended_on_exception(*r)) << "byte " << i << ": " << r->detail;
    }
    // Many edits are seen; not those that make a state another (a toy state is raw bytes)
    // or change a counter kept loosely.
    EXPECT_GT(refused, positions / 4) << refused << " of " << positions;
    std::filesystem::remove(c.file);
    std::filesystem::remove(damaged);
  }
}

/// A checkpoint's contents, read and written as explore_sequential lays them out.
struct Image {
  std::uint64_t n = 0;
  struct Entry {
    std::uint64_t parent = 0, action = 0;
    std::vector<std::uint8_t> bytes;
  };
  std::vector<Entry> states;
  std::uint64_t head = 0, pushed = 0, level = 0;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> levels, stack;
  std::uint64_t first_end = 0;
  std::vector<std::uint64_t> ends;
  std::vector<std::array<std::uint64_t, 3>> edges;
  std::array<std::uint64_t, 6> counters{};  // transitions, depth, expanded, reduced, depth, next

  explicit Image(const std::string& file) {
    CheckpointReader r(file, "toy");
    states.resize(r.number());
    for (Entry& e : states) {
      e.parent = r.number();
      e.action = r.number();
      r.bytes(e.bytes);
    }
    head = r.number();
    pushed = r.number();
    level = r.number();
    for (auto* list : {&levels, &stack}) {
      list->resize(r.number());
      for (auto& [id, depth] : *list) {
        id = r.number();
        depth = r.number();
      }
    }
    first_end = r.number();
    ends.resize(r.number());
    for (auto& e : ends) e = r.number();
    edges.resize(r.number());
    for (auto& e : edges)
      for (auto& v : e) v = r.number();
    for (auto& v : counters) v = r.number();
    r.end();
  }
  void write(const std::string& file) const {
    CheckpointWriter w(file, "toy");
    w.number(states.size());
    for (const Entry& e : states) {
      w.number(e.parent);
      w.number(e.action);
      w.bytes(e.bytes);
    }
    w.number(head);
    w.number(pushed);
    w.number(level);
    for (const auto* list : {&levels, &stack}) {
      w.number(list->size());
      for (const auto& [id, depth] : *list) {
        w.number(id);
        w.number(depth);
      }
    }
    w.number(first_end);
    w.number(ends.size());
    for (const auto e : ends) w.number(e);
    w.number(edges.size());
    for (const auto& e : edges)
      for (const auto v : e) w.number(v);
    for (const auto v : counters) w.number(v);
    w.commit();
  }
};

TEST(Checkpoint, AnInconsistentCheckpointIsRefusedBeforeAnyStateIsExpanded) {
  struct Edit {
    SearchOrder order;
    const char* what;  ///< In the message.
    std::function<void(Image&)> edit;
  };
  const std::vector<Edit> edits{
      // The adversarial round's edit: a BFS frontier emptied, which resumed to `holds`.
      {SearchOrder::Bfs, "an empty frontier", [](Image& i) { i.head = i.pushed; }},
      {SearchOrder::Bfs, "the frontier's end", [](Image& i) { --i.pushed; }},
      {SearchOrder::Bfs, "the frontier's head", [](Image& i) { i.head = i.pushed + 1; }},
      {SearchOrder::Bfs, "levels out of order",
       [](Image& i) { i.levels.insert(i.levels.begin() + 1, i.levels[1]); }},
      {SearchOrder::Bfs, "outside its level", [](Image& i) { ++i.levels[2].first; }},
      {SearchOrder::Bfs, "the frontier's level is not its head's", [](Image& i) { ++i.level; }},
      {SearchOrder::Bfs, "a depth-first frontier",
       [](Image& i) {
         i.stack.push_back({0, 0});
       }},
      {SearchOrder::Bfs, "a parent", [](Image& i) { i.states[5].parent = 6; }},
      {SearchOrder::Bfs, "breadth-first order",
       [](Image& i) { std::swap(i.states[40].parent, i.states[60].parent); }},
      {SearchOrder::Bfs, "an initial state", [](Image& i) { i.states[0].action = 1; }},
      {SearchOrder::Bfs, "stored twice", [](Image& i) { i.states[7].bytes = i.states[6].bytes; }},
      {SearchOrder::Bfs, "the wrong size", [](Image& i) { i.states[7].bytes.pop_back(); }},
      {SearchOrder::Bfs, "the first valid end", [](Image& i) { i.first_end = 1; }},
      {SearchOrder::Bfs, "the valid ends", [](Image& i) { i.ends.push_back(3); }},
      {SearchOrder::Bfs, "an edge the search never drew",
       [](Image& i) {
         i.edges.push_back({i.states.size() - 1, 0, 0});
       }},
      {SearchOrder::Bfs, "an edge the search never drew",
       [](Image& i) { i.edges[0][1] = i.edges[0][0]; }},
      {SearchOrder::Bfs, "an edge", [](Image& i) { i.edges[0][1] = i.states.size(); }},
      {SearchOrder::Bfs, "fewer transitions", [](Image& i) { i.counters[0] = 3; }},
      {SearchOrder::Bfs, "the depth is not", [](Image& i) { ++i.counters[1]; }},
      {SearchOrder::Bfs, "the states expanded", [](Image& i) { ++i.counters[2]; }},
      {SearchOrder::Bfs, "stubborn sets", [](Image& i) { i.counters[3] = 1; }},
      {SearchOrder::Bfs, "the level being expanded", [](Image& i) { ++i.counters[4]; }},
      {SearchOrder::Bfs, "the level being expanded", [](Image& i) { --i.counters[5]; }},
      {SearchOrder::Dfs, "a state twice on the frontier",
       [](Image& i) { i.stack.push_back(i.stack.back()); }},
      {SearchOrder::Dfs, "a frontier state",
       [](Image& i) { i.stack.back().first = i.states.size(); }},
      {SearchOrder::Dfs, "a frontier depth", [](Image& i) { ++i.stack.back().second; }},
      {SearchOrder::Dfs, "an empty frontier", [](Image& i) { i.stack.clear(); }},
      {SearchOrder::Dfs, "a breadth-first frontier", [](Image& i) { i.pushed = 1; }},
      {SearchOrder::Dfs, "a parent never expanded",
       [](Image& i) {  // A state's parent made a frontier state as deep as the parent was.
         std::vector<std::uint64_t> depth(i.states.size());
         for (std::size_t v = 0; v < depth.size(); ++v)
           if (i.states[v].parent != 0) depth[v] = depth[i.states[v].parent - 1] + 1;
         for (std::size_t v = depth.size(); v-- > 1;)
           for (const auto& [id, d] : i.stack)
             if (id < v && i.states[v].parent != 0 && d == depth[i.states[v].parent - 1] &&
                 id + 1 != i.states[v].parent) {
               i.states[v].parent = id + 1;
               return;
             }
       }},
  };
  const Stopped bfs = stopped(SearchOrder::Bfs, "sortcheck-checkpoint-bfs.bin");
  const Stopped dfs = stopped(SearchOrder::Dfs, "sortcheck-checkpoint-dfs.bin");
  const std::string edited = path("sortcheck-checkpoint-edited.bin");
  for (const Stopped* c : {&bfs, &dfs}) {  // Read and written again, it resumes as it was.
    const SearchOrder order = c == &bfs ? SearchOrder::Bfs : SearchOrder::Dfs;
    Image(c->file).write(edited);
    const auto r = resume(edited, order);
    ASSERT_TRUE(r && same(*r, c->whole)) << order_name(order);
  }
  for (const Edit& e : edits) {
    Image image((e.order == SearchOrder::Bfs ? bfs : dfs).file);
    e.edit(image);
    image.write(edited);
    try {
      const auto r =
          explore(small, small_plain, {.order = e.order, .resume = edited, .fingerprint = "toy"});
      ADD_FAILURE() << e.what << ": resumed to " << verdict_name(r.verdict) << " "
                    << stop_name(r.stop) << ", " << r.stats.states << " states";
    } catch (const CheckpointError& error) {
      EXPECT_NE(std::string(error.what()).find(e.what), std::string::npos)
          << e.what << ": " << error.what();
    }
  }
  for (const auto& f : {bfs.file, dfs.file, edited}) std::filesystem::remove(f);
}

TEST(Checkpoint, ACheckpointThatCannotBeWrittenIsAWarningAndTheSearchGoesOn) {
  const std::string file =
      (std::filesystem::temp_directory_path() / "sortcheck-no-such-dir" / "x.ck").string();
  const Counters counters{.k = 2, .n = 30};
  const std::span<const Property<Counters>> none;
  const auto whole = explore(counters, none);
  // Every expansion's periodic checkpoint fails; the search ends as if none were asked for.
  ::testing::internal::CaptureStderr();
  const auto periodic =
      explore(counters, none, {.checkpoint = file, .checkpoint_seconds = 0, .fingerprint = "toy"});
  const std::string warnings = ::testing::internal::GetCapturedStderr();
  EXPECT_TRUE(same(periodic, whole));
  EXPECT_NE(warnings.find("warning: " + file + ": cannot write the checkpoint ("),
            std::string::npos)
      << warnings;
  // The last checkpoint, when a bound stops the search: the result is still returned.
  calls = 0;
  const std::array stopping{Property<Counters>{"stop", "test", Expectation::Always, &stop_at_500}};
  ::testing::internal::CaptureStderr();
  const auto last = explore(counters, std::span<const Property<Counters>>(stopping),
                            {.checkpoint = file, .fingerprint = "toy"});
  const std::string warning = ::testing::internal::GetCapturedStderr();
  clear_interrupt();
  EXPECT_EQ(last.stop, Stop::Interrupted);
  EXPECT_NE(warning.find("cannot write the checkpoint"), std::string::npos) << warning;
}

}  // namespace
}  // namespace sortcheck::checker
