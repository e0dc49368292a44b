/// Output files and checkpoints (issue 20): a symbolic link's target is replaced and the link
/// kept; a FIFO or a device is written in place, never replaced; a checkpoint whose
/// directory cannot take a file is refused before the search; one that fails during the
/// search is a warning; and a checkpoint with any one byte changed is refused with exit 2,
/// or resumes to the uninterrupted run's verdict and counts.

#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "binary.hpp"

namespace {

namespace fs = std::filesystem;
using sortcheck::cli::testing::example;
using sortcheck::cli::testing::read_text;
using sortcheck::cli::testing::run;
using sortcheck::cli::testing::signal_after;
using sortcheck::cli::testing::start;
using sortcheck::cli::testing::temp_dir;
using sortcheck::cli::testing::untimed;
using sortcheck::cli::testing::write_text;

/// `check` on the §4 example under async: violated (stuck), about 98,000 states.
[[nodiscard]] std::vector<std::string> section4(std::vector<std::string> more) {
  std::vector<std::string> args{"check", example("paper-section4.toml"), "--semantics", "async",
                                "--quiet"};
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

[[nodiscard]] bool is_char_device(const fs::path& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
}

TEST(Output, ThroughASymbolicLinkItsTargetIsReplacedAndTheLinkKept) {
  const fs::path dir = temp_dir() / "links";
  fs::create_directories(dir / "real");
  const fs::path target = dir / "real" / "trace.json", link = dir / "trace.json";
  write_text(target, "old");
  fs::create_symlink("real/trace.json", link);
  const fs::path dangling = dir / "new.json";  // A link to a file not made yet.
  fs::create_symlink("real/new.json", dangling);
  const auto r = run(section4({"--trace-json", link.string(), "--msc", dangling.string()}));
  ASSERT_EQ(r.exit, 1) << r.err;
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_TRUE(fs::is_symlink(dangling));
  EXPECT_NE(read_text(target).find("\"steps\""), std::string::npos);
  EXPECT_NE(read_text(dir / "real" / "new.json").find("<svg"), std::string::npos);
}

TEST(Output, AFifoIsWrittenInPlace) {
  const fs::path fifo = temp_dir() / "trace.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Opened for reading first, without blocking, so the writer's open cannot hang; read on a
  // thread, so a trace longer than the pipe's buffer cannot either.
  const int fd = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(fd, 0);
  std::atomic<bool> done = false;
  std::string got;
  std::thread reader([&] {
    char buffer[4096];
    for (;;) {
      pollfd p{.fd = fd, .events = POLLIN, .revents = 0};
      ::poll(&p, 1, 50);
      const ssize_t n = ::read(fd, buffer, sizeof buffer);
      if (n > 0) got.append(buffer, static_cast<std::size_t>(n));
      if (n <= 0 && done) return;
    }
  });
  const auto r = run(section4({"--trace-json", fifo.string()}));
  done = true;
  reader.join();
  ::close(fd);
  EXPECT_EQ(r.exit, 1) << r.err;
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode)) << "the FIFO was replaced";
  EXPECT_NE(got.find("\"steps\""), std::string::npos) << got.substr(0, 200);
}

TEST(Output, ADeviceIsWrittenInPlaceAndAFailedWriteToItExitsTwo) {
  // Through links in the temporary directory: a writer that renamed over its path would
  // replace the links, never the devices.
  const fs::path null = temp_dir() / "null-link", full = temp_dir() / "full-link";
  fs::create_symlink("/dev/null", null);
  fs::create_symlink("/dev/full", full);
  const auto written = run(section4({"--trace", null.string(), "--checkpoint", null.string()}));
  EXPECT_EQ(written.exit, 1) << written.err;
  EXPECT_TRUE(fs::is_symlink(null));
  EXPECT_TRUE(is_char_device("/dev/null"));
  const auto csv = run({"simulate", example("paper-section4.toml"), "--runs", "3", "--quiet",
                        "--csv", full.string()});
  EXPECT_EQ(csv.exit, 2) << csv.err;
  EXPECT_NE(csv.err.find(full.string() + ": cannot write: No space left on device"),
            std::string::npos)
      << csv.err;
  EXPECT_TRUE(fs::is_symlink(full));
  EXPECT_TRUE(is_char_device("/dev/full"));
}

TEST(Checkpoint, ADirectoryThatCannotTakeAFileIsRefusedBeforeTheSearch) {
  // /proc passes access(W_OK) for root, yet takes no new file.
  const auto r = run(section4({"--checkpoint", "/proc/x.ck"}));
  EXPECT_EQ(r.exit, 2) << r.err;
  EXPECT_NE(r.err.find("--checkpoint /proc/x.ck: cannot write in /proc"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.out.find("result:"), std::string::npos) << "searched first: " << r.out;
}

TEST(Checkpoint, ACheckpointThatFailsDuringTheSearchIsAWarningAndTheSummaryPrints) {
  // A search far longer than the test, stopped by an interrupt. The checkpoint's directory
  // goes once the first periodic checkpoint is there (the up-front check passed, the search
  // runs), so the next periodic checkpoints and the interrupt's last one fail.
  const fs::path dir = temp_dir() / "vanishing";
  fs::create_directories(dir);
  const fs::path out = temp_dir() / "vanishing.out", err = temp_dir() / "vanishing.err";
  const int pid = start({"check", example("infeasible-4-4.toml"), "--strategy", "priority",
                         "--semantics", "async", "--reduce", "none", "--quiet", "--checkpoint",
                         (dir / "x.ck").string(), "--checkpoint-every", "1"},
                        out, err);
  for (int i = 0; i < 1200 && !fs::exists(dir / "x.ck"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  fs::remove_all(dir);
  EXPECT_EQ(signal_after(pid, SIGINT, 1500), 3) << read_text(err);
  const std::string summary = read_text(out), warnings = read_text(err);
  EXPECT_NE(summary.find("result: incomplete"), std::string::npos) << summary;
  EXPECT_NE(summary.find("states: "), std::string::npos) << summary;
  EXPECT_NE(
      warnings.find("warning: " + (dir / "x.ck").string() + ": cannot write the checkpoint ("),
      std::string::npos)
      << warnings;
}

[[nodiscard]] std::string read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Checkpoint, AnyOneByteChangedIsRefusedWithExitTwoOrResumesToTheSameVerdictAndCounts) {
  const auto whole = run(section4({}));
  ASSERT_EQ(whole.exit, 1) << whole.err;
  const fs::path file = temp_dir() / "section4.ck", damaged = temp_dir() / "section4-damaged.ck";
  const auto stopped = run(section4({"--time-limit", "0.02", "--checkpoint", file.string()}));
  ASSERT_EQ(stopped.exit, 3) << stopped.err;
  const std::string good = read_bytes(file);
  ASSERT_GT(good.size(), 100u);
  const auto resumed = run(section4({"--resume", file.string()}));
  ASSERT_EQ(untimed(resumed.out), untimed(whole.out)) << resumed.err;
  // The adversarial round found wrong verdicts, aborts and crashes among 470 bit flips.
  constexpr std::size_t positions = 120;  // Spread from the first byte to the last.
  for (std::size_t k = 0; k < positions; ++k) {
    const std::size_t i = k * (good.size() - 1) / (positions - 1);
    std::string bytes = good;
    bytes[i] = static_cast<char>(bytes[i] ^ (1 << (k % 8)));
    std::ofstream(damaged, std::ios::binary) << bytes;
    const auto r = run(section4({"--resume", damaged.string()}));
    if (r.exit == 2) {
      EXPECT_NE(r.err.find(damaged.string() + ": "), std::string::npos) << i << ": " << r.err;
      EXPECT_EQ(r.out.find("result:"), std::string::npos) << i << ": " << r.out;
    } else {
      EXPECT_EQ(untimed(r.out), untimed(whole.out)) << "byte " << i << ", exit " << r.exit;
    }
  }
}

}  // namespace
