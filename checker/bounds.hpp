#pragma once
/// The bounds of a run (CheckOptions): time, memory and interrupts, polled by the searches,
/// the termination analysis and whatever builds a run's outputs afterwards.

#include <chrono>
#include <cstdint>
#include <limits>
#include <optional>

#include "checker/options.hpp"
#include "checker/process_memory.hpp"

namespace sortcheck::checker {

using Clock = std::chrono::steady_clock;

/// SIGINT and SIGTERM ask every search to stop: the first sets a flag they poll (the run
/// ends `incomplete`, bound `interrupted`); a second one ends the process as the default
/// action would. Call once, from the program's main.
void catch_interrupts();
/// A stop was asked for (a signal, or request_stop()).
[[nodiscard]] bool interrupted();
/// As a signal would; clear_interrupt() undoes it (tests).
void request_stop();
void clear_interrupt();

/// When this process started (as near as a static initializer can tell): the origin of a
/// command's time limit, and of the seconds its summary reports.
[[nodiscard]] Clock::time_point process_start();

/// A limit in MiB as bytes; saturates rather than wrapping.
[[nodiscard]] constexpr std::uint64_t mib_to_bytes(std::uint64_t mib) {
  constexpr std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
  return mib > (max >> 20) ? max : mib << 20;
}

/// What stopped a run before its verdict.
enum class Bound { None, MaxStates, TimeLimit, MemoryLimit, Interrupted, Cancelled };
/// As the summary's `bound:` names it ("" for None).
[[nodiscard]] constexpr const char* bound_name(Bound b) {
  switch (b) {
    case Bound::None: return "";
    case Bound::MaxStates: return "max-states";
    case Bound::TimeLimit: return "time-limit";
    case Bound::MemoryLimit: return "memory-limit";
    case Bound::Interrupted: return "interrupted";
    case Bound::Cancelled: return "cancelled";
  }
  return "";
}

/// The search's end a bound gives (Stop::None for Bound::None).
[[nodiscard]] constexpr Stop stop_of(Bound b) {
  switch (b) {
    case Bound::None: return Stop::None;
    case Bound::MaxStates: return Stop::MaxStates;
    case Bound::TimeLimit: return Stop::TimeLimit;
    case Bound::MemoryLimit: return Stop::MemoryLimit;
    case Bound::Interrupted: return Stop::Interrupted;
    case Bound::Cancelled: return Stop::Cancelled;
  }
  return Stop::None;
}

/// When `options` bound the run: the time limit counts from `options.time_origin`, else
/// from `start`; memory is the whole process's resident set, and what a visited set's
/// index doubling would add to it (growth_budget()).
class Bounds {
 public:
  Bounds(const CheckOptions& options, Clock::time_point start);
  /// The time, memory or interrupt bound passed, if any. Reads the resident set every
  /// 1024th call.
  [[nodiscard]] Bound passed();
  [[nodiscard]] Bound passed(Clock::time_point now);
  /// The budget a visited set's index doublings ask; a refused one is the memory limit
  /// passed. The store given it must not outlive these bounds.
  [[nodiscard]] GrowthBudget& growth_budget() { return budget_; }

 private:
  std::optional<Clock::time_point> deadline_;
  std::uint64_t memory_bytes_ = 0;  ///< 0: none.
  const std::atomic<bool>* cancel_ = nullptr;
  std::uint64_t calls_ = 0;
  GrowthBudget budget_;
};

}  // namespace sortcheck::checker
