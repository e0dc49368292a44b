#pragma once
/// Checkpoints of the one-thread search (CheckOptions::checkpoint, ::resume): every stored
/// state with its parent, in id order, the frontier, the valid ends and edges found so far,
/// and the counters; enough for the search to go on to the verdict and counts an
/// uninterrupted run reaches. A fingerprint the caller gives (what was searched, under
/// which settings) must match for a checkpoint to be resumed.
///
/// The file: "sortcheck-checkpoint 2\n", the fingerprint's length and bytes, then LEB128
/// numbers and byte strings as written by `CheckpointWriter`, and last the XXH3-64 checksum
/// of everything before it (8 bytes, little-endian). A reader checks the checksum before it
/// parses anything, so a damaged file is refused, never resumed; the search then checks
/// what it reads for consistency too. Written as an OutputFile (checker/output_file.hpp):
/// a failed write leaves the last checkpoint.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "checker/output_file.hpp"

namespace sortcheck::checker {

/// A checkpoint that cannot be written or read back (exit 2 at the command line).
struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr std::string_view checkpoint_magic = "sortcheck-checkpoint 2\n";

/// The XXH3-64 hash of a byte stream given in pieces.
class Checksum {
 public:
  Checksum();
  ~Checksum();
  Checksum(const Checksum&) = delete;
  Checksum& operator=(const Checksum&) = delete;
  void update(std::span<const std::uint8_t> bytes);
  [[nodiscard]] std::uint64_t digest() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

class CheckpointWriter {
 public:
  /// Starts the checkpoint `path` of `fingerprint`. Throws CheckpointError.
  CheckpointWriter(std::filesystem::path path, std::string_view fingerprint);
  void number(std::uint64_t v) {
    if (buffer_.size() + 10 > buffer_bytes) flush();
    for (;; v >>= 7) {
      buffer_.push_back(static_cast<std::uint8_t>((v & 0x7F) | (v >= 0x80 ? 0x80 : 0)));
      if (v < 0x80) return;
    }
  }
  void bytes(std::span<const std::uint8_t> b);
  /// Completes the file and puts it in place. Throws CheckpointError.
  void commit();

 private:
  static constexpr std::size_t buffer_bytes = std::size_t{1} << 16;
  /// Hashes and writes what is buffered.
  void flush();
  [[noreturn]] void fail(const OutputError& e) const;
  std::filesystem::path path_;
  std::optional<OutputFile> file_;
  Checksum checksum_;
  std::vector<std::uint8_t> buffer_;
};

class CheckpointReader {
 public:
  /// Opens `path` and checks it whole before anything else is read: a regular file, a
  /// sortcheck checkpoint of this format, its checksum, and that it is one of `fingerprint`.
  /// Throws CheckpointError naming the file and what is wrong.
  CheckpointReader(const std::filesystem::path& path, std::string_view fingerprint);
  [[nodiscard]] std::uint64_t number() {
    std::uint64_t v = 0;
    for (int shift = 0;; shift += 7) {
      const int c = get();
      if (c < 0) fail("cut short");
      if (shift > 63 || (shift == 63 && (c & 0x7E) != 0)) fail("a number of more than 64 bits");
      v |= static_cast<std::uint64_t>(c & 0x7F) << shift;
      if ((c & 0x80) == 0) return v;
    }
  }
  /// A number that must be below `bound`; else fail(what).
  [[nodiscard]] std::uint64_t number_below(std::uint64_t bound,
                                           std::string_view what = "a number") {
    const std::uint64_t v = number();
    if (v >= bound) fail(std::string(what) + " out of range");
    return v;
  }
  /// A count of items, each at least `min_bytes` long in the file, below `bound`: one the
  /// rest of the file cannot hold is refused before anything is allocated for it.
  [[nodiscard]] std::uint64_t count_below(std::uint64_t bound, std::size_t min_bytes,
                                          std::string_view what) {
    const std::uint64_t n = number_below(bound, what);
    if (n > left() / min_bytes) fail(std::string(what) + ": more than the file holds");
    return n;
  }
  void bytes(std::vector<std::uint8_t>& out);
  /// Throws CheckpointError: "FILE: a damaged checkpoint (WHAT)".
  [[noreturn]] void fail(std::string_view what) const;
  /// The file must end here.
  void end() {
    if (left() != 0) fail("bytes after the end");
  }

 private:
  /// The next byte, or -1 at the end of the checked bytes.
  int get() {
    if (pos_ == buffer_.size() && !refill()) return -1;
    return buffer_[pos_++];
  }
  [[nodiscard]] std::uint64_t left() const { return unread_ + (buffer_.size() - pos_); }
  bool refill();
  std::string path_;
  std::ifstream in_;
  std::uint64_t unread_ = 0;  ///< Checked bytes still in the file, past the buffer.
  std::vector<std::uint8_t> buffer_;
  std::size_t pos_ = 0;
};

}  // namespace sortcheck::checker
