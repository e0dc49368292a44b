#pragma once
/// Checkpoints of the one-thread search (CheckOptions::checkpoint, ::resume): every stored
/// state with its parent, in id order, the frontier, the valid ends and edges found so far,
/// and the counters; enough for the search to go on to the verdict and counts an
/// uninterrupted run reaches. A fingerprint the caller gives (what was searched, under
/// which settings) must match for a checkpoint to be resumed.
///
/// The file: "sortcheck-checkpoint 1\n", the fingerprint's length and bytes, then LEB128
/// numbers and byte strings as written by `CheckpointWriter`. Written to a temporary file
/// beside the target and renamed: a failed write leaves the last checkpoint.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace sortcheck::checker {

/// A checkpoint that cannot be written or read back (exit 2 at the command line).
struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr std::string_view checkpoint_magic = "sortcheck-checkpoint 1\n";

class CheckpointWriter {
 public:
  CheckpointWriter(std::filesystem::path path, std::string_view fingerprint)
      : path_(std::move(path)), temp_(path_.string() + ".partial"), out_(temp_, std::ios::binary) {
    if (!out_) throw CheckpointError(path_.string() + ": cannot write the checkpoint");
    out_ << checkpoint_magic;
    bytes(std::span(reinterpret_cast<const std::uint8_t*>(fingerprint.data()), fingerprint.size()));
  }
  void number(std::uint64_t v) {
    for (;; v >>= 7) {
      out_.put(static_cast<char>((v & 0x7F) | (v >= 0x80 ? 0x80 : 0)));
      if (v < 0x80) return;
    }
  }
  void bytes(std::span<const std::uint8_t> b) {
    number(b.size());
    out_.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  }
  /// Completes the file and puts it in place.
  void commit() {
    out_.close();
    std::error_code ec;
    if (!out_ || (std::filesystem::rename(temp_, path_, ec), ec)) {
      std::filesystem::remove(temp_, ec);
      throw CheckpointError(path_.string() + ": cannot write the checkpoint");
    }
  }

 private:
  std::filesystem::path path_, temp_;
  std::ofstream out_;
};

class CheckpointReader {
 public:
  /// Opens `path`; throws unless it is a checkpoint of `fingerprint`.
  CheckpointReader(const std::filesystem::path& path, std::string_view fingerprint)
      : path_(path.string()), in_(path, std::ios::binary) {
    std::string magic(checkpoint_magic.size(), '\0');
    if (!in_ || !in_.read(magic.data(), static_cast<std::streamsize>(magic.size())) ||
        magic != checkpoint_magic)
      throw CheckpointError(path_ + ": not a sortcheck checkpoint");
    std::vector<std::uint8_t> saved;
    bytes(saved);
    if (std::string_view(reinterpret_cast<const char*>(saved.data()), saved.size()) != fingerprint)
      throw CheckpointError(path_ +
                            ": a checkpoint of another search (scenario, strategy set, semantics, "
                            "readings, properties or search options differ)");
  }
  [[nodiscard]] std::uint64_t number() {
    std::uint64_t v = 0;
    for (int shift = 0;; shift += 7) {
      const int c = in_.get();
      if (c == std::char_traits<char>::eof() || shift > 63) fail();
      v |= static_cast<std::uint64_t>(c & 0x7F) << shift;
      if ((c & 0x80) == 0) return v;
    }
  }
  /// A number that must be below `bound`.
  [[nodiscard]] std::uint64_t number_below(std::uint64_t bound) {
    const std::uint64_t v = number();
    if (v >= bound) fail();
    return v;
  }
  void bytes(std::vector<std::uint8_t>& out) {
    const std::uint64_t n = number_below(std::uint64_t{1} << 32);
    out.resize(n);
    if (n != 0 && !in_.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(n)))
      fail();
  }
  [[noreturn]] void fail() const { throw CheckpointError(path_ + ": a damaged checkpoint"); }
  /// The file must end here.
  void end() {
    if (in_.get() != std::char_traits<char>::eof()) fail();
  }

 private:
  std::string path_;
  std::ifstream in_;
};

}  // namespace sortcheck::checker
