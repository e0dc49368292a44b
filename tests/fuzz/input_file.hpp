#pragma once
/// A fuzz input as a file, for the loaders that read a path (load_family, run_replay).

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace sortcheck::fuzz {

/// Writes `data` to this process's scratch file under $TMPDIR (scripts/fuzz.sh points it at
/// the run's scratch directory) and returns its path; each call overwrites the last input.
[[nodiscard]] inline std::string input_file(const std::uint8_t* data, std::size_t size,
                                            const char* suffix) {
  static const std::string path =
      (std::filesystem::temp_directory_path() /
       ("sortcheck-fuzz-" + std::to_string(::getpid()) + suffix))
          .string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) std::abort();  // The harness cannot work; not a finding in the code under test.
  return path;
}

}  // namespace sortcheck::fuzz
