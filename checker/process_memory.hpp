#pragma once
/// Resident memory of this process, read from the operating system.

#include <atomic>
#include <cstddef>
#include <cstdint>

namespace sortcheck::checker {

/// Current resident set size in bytes, or 0 if unknown.
[[nodiscard]] std::uint64_t current_rss_bytes();
/// Peak resident set size in bytes, or 0 if unknown.
[[nodiscard]] std::uint64_t peak_rss_bytes();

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
