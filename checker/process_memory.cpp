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

std::uint64_t physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return 0;
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
}

std::uint64_t address_space_left_bytes() {
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return 0;
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  unsigned long size = 0;
  const bool read = f != nullptr && std::fscanf(f, "%lu", &size) == 1;
  if (f != nullptr) std::fclose(f);
  const std::uint64_t used =
      read ? static_cast<std::uint64_t>(size) * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE))
           : 0;
  const auto cap = static_cast<std::uint64_t>(limit.rlim_cur);
  return cap > used ? cap - used : 1;  // 1: nothing left, but a limit.
}

namespace {

/// "8.0 GiB", or "512 MiB" below a GiB.
[[nodiscard]] std::string gib(std::uint64_t bytes) {
  char text[32];
  const auto b = static_cast<double>(bytes);
  if (bytes < (std::uint64_t{1} << 30))
    std::snprintf(text, sizeof text, "%.0f MiB", b / (1u << 20));
  else
    std::snprintf(text, sizeof text, "%.1f GiB", b / (1u << 30));
  return text;
}

}  // namespace

std::string allocation_refusal(std::uint64_t bytes, std::uint64_t limit_bytes) {
  const auto refuse = [&](std::uint64_t has, const char* what) {
    return gib(bytes) + ", more than the " + gib(has) + " " + what;
  };
  if (limit_bytes != 0) {
    const std::uint64_t rss = current_rss_bytes();
    if (rss >= limit_bytes || bytes > limit_bytes - rss)
      return refuse(rss < limit_bytes ? limit_bytes - rss : 0, "--memory-limit leaves");
  }
  if (const std::uint64_t ram = physical_memory_bytes(); ram != 0 && bytes > ram)
    return refuse(ram, "of physical memory this machine has");
  if (const std::uint64_t left = address_space_left_bytes(); left != 0 && bytes > left)
    return refuse(left, "of address space left under the process's limit (ulimit -v)");
  return {};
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
