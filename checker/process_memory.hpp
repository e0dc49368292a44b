#pragma once
/// Resident memory of this process, read from the operating system.

#include <cstdint>

namespace sortcheck::checker {

/// Current resident set size in bytes, or 0 if unknown.
[[nodiscard]] std::uint64_t current_rss_bytes();
/// Peak resident set size in bytes, or 0 if unknown.
[[nodiscard]] std::uint64_t peak_rss_bytes();

}  // namespace sortcheck::checker
