#pragma once
/// The files a command reads and writes. Every output is written whole or not at all: to a
/// temporary file beside it, then renamed over it (through a symbolic link, over its
/// target); a device or FIFO is written in place (checker/output_file.hpp). Each is checked
/// before the search starts, so a bad path costs nothing (docs/cli.md "Output files").

#include <initializer_list>
#include <string>

namespace sortcheck::cli {

/// A scenario or family file's text. Throws UsageError: not a file, too large, unreadable.
[[nodiscard]] std::string read_file(const std::string& path);

/// Writes `text` to `path` (checker::OutputFile): a regular file atomically, so a write
/// error (a full disk, a file-size limit) leaves whatever was there before; a device or FIFO
/// in place. Throws UsageError naming the path and the error.
void write_file(const std::string& path, const std::string& text);

/// Checks, before anything runs, that each non-empty path of `outputs` can be written: not a
/// directory, not one of `inputs`, and either a device or FIFO this process may write, or
/// in an existing directory where a probe file can be made and removed (so /proc and
/// read-only mounts are refused), not named twice. Throws UsageError naming the option and
/// the path.
struct Output {
  const char* option;  ///< "--trace", ...
  const std::string& path;
};
void check_outputs(std::initializer_list<Output> outputs,
                   std::initializer_list<std::string> inputs);

/// Checks that `dir` is a directory, or can be made one, that this process may write.
void check_output_dir(const char* option, const std::string& dir);

/// Standard output, flushed: false if a write to it failed (a closed pipe, a full disk).
[[nodiscard]] bool flush_stdout();

}  // namespace sortcheck::cli
