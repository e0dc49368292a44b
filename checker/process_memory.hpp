#pragma once
/// Resident memory of this process, read from the operating system.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>

namespace sortcheck::checker {

/// Current resident set size in bytes, or 0 if unknown.
[[nodiscard]] std::uint64_t current_rss_bytes();
/// Peak resident set size in bytes, or 0 if unknown.
[[nodiscard]] std::uint64_t peak_rss_bytes();
/// The machine's physical memory in bytes (sysconf), or 0 if unknown.
[[nodiscard]] std::uint64_t physical_memory_bytes();
/// The address space this process may still map under its RLIMIT_AS (`ulimit -v`): the
/// soft limit less the current virtual size; 0 when there is no limit (or it is unknown).
[[nodiscard]] std::uint64_t address_space_left_bytes();

/// Why `bytes` more cannot be allocated before a search starts: against `limit_bytes` (the
/// process's resident set, 0 for none), the machine's physical memory and the address space
/// left under RLIMIT_AS. Empty if it fits; else "X, more than the Y ... has" (what is needed).
[[nodiscard]] std::string allocation_refusal(std::uint64_t bytes, std::uint64_t limit_bytes);

/// What `--memory-limit` leaves the visited set's indexes when they double: a doubling
/// that would carry the process's resident set past the limit is refused. The index then
/// fills past its usual load (to 15/16 at most, where it grows whatever the budget says),
/// and `Bounds::passed`, polled after every expansion, reports the memory limit: the search
/// ends `incomplete` before the doubling that would have passed it.
class GrowthBudget {
 public:
  /// No limit when `limit_bytes` is 0.
  explicit GrowthBudget(std::uint64_t limit_bytes = 0) : limit_bytes_(limit_bytes) {}
  /// Whether the process may take `bytes` more; once it may not, it never may again.
  [[nodiscard]] bool allows(std::size_t bytes);
  [[nodiscard]] bool refused() const { return refused_.load(std::memory_order_relaxed); }

 private:
  std::uint64_t limit_bytes_;
  std::atomic<bool> refused_{false};
};

}  // namespace sortcheck::checker
