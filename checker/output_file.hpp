#pragma once
/// An output file (a trace, a chart, a checkpoint) written whole or not at all where that
/// can be done: a regular file, or a new one, is written to a temporary file beside it and
/// renamed over it, so a failed write leaves what was there. Through a symbolic link the
/// link's target is the file replaced, and the link stays. A device, a FIFO or a socket is
/// written in place: opened and written, never replaced (as `echo > /dev/null` does).

#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace sortcheck::checker {

/// An output that cannot be written: "PATH: cannot write: REASON".
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::string& path, const std::string& reason)
      : std::runtime_error(path + ": cannot write: " + reason), reason_(reason) {}
  [[nodiscard]] const std::string& reason() const { return reason_; }

 private:
  std::string reason_;
};

/// The directory `file` is in: its parent, or "." for a bare name.
[[nodiscard]] std::filesystem::path directory_of(const std::filesystem::path& file);

/// Where a write of `path` lands: `path` with every symbolic link of its last component
/// followed (a dangling link's target is the file to create). Throws OutputError on a loop.
[[nodiscard]] std::filesystem::path output_target(const std::filesystem::path& path);

/// Whether a write of `path` goes in place (an existing device, FIFO or socket) rather than
/// through a temporary file and a rename.
[[nodiscard]] bool written_in_place(const std::filesystem::path& path);

class OutputFile {
 public:
  /// Opens `path` for writing (output_target()). Throws OutputError naming `path`.
  explicit OutputFile(std::filesystem::path path);
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  /// Unless commit() succeeded, the temporary file is removed: the old file stays.
  ~OutputFile();

  /// Appends `bytes`. Throws OutputError (e.g. a full disk, /dev/full).
  void write(std::span<const std::uint8_t> bytes);
  void write(std::string_view text) {
    write(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
  }
  /// Completes the file: closes it and, unless written in place, renames it over the target.
  void commit();

 private:
  [[noreturn]] void fail(int error);
  std::filesystem::path path_, target_;
  std::string temp_;  ///< Empty when written in place.
  int fd_ = -1;
};

}  // namespace sortcheck::checker
