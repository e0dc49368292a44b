#include "checker/process_memory.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>

namespace sortcheck::checker {

std::uint64_t current_rss_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (f == nullptr) return 0;
  unsigned long size = 0, resident = 0;
  const int n = std::fscanf(f, "%lu %lu", &size, &resident);
  std::fclose(f);
  if (n != 2) return 0;
  return static_cast<std::uint64_t>(resident) * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

std::uint64_t peak_rss_bytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return static_cast<std::uint64_t>(usage.ru_maxrss) * 1024;  // Linux reports KiB.
}

bool GrowthBudget::allows(std::size_t bytes) {
  if (refused()) return false;
  if (limit_bytes_ == 0) return true;
  const std::uint64_t rss = current_rss_bytes();
  if (rss <= limit_bytes_ && bytes <= limit_bytes_ - rss) return true;
  refused_.store(true, std::memory_order_relaxed);
  return false;
}

}  // namespace sortcheck::checker
