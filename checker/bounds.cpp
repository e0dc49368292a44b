#include "checker/bounds.hpp"

#include <atomic>
#include <csignal>

#include "checker/process_memory.hpp"

namespace sortcheck::checker {

namespace {

const Clock::time_point started = Clock::now();
std::atomic<bool> stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");

extern "C" void on_interrupt(int) { stop_requested.store(true); }

}  // namespace

void catch_interrupts() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // A second signal: the default action.
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

Clock::time_point process_start() { return started; }

bool interrupted() { return stop_requested.load(std::memory_order_relaxed); }
void request_stop() { stop_requested.store(true); }
void clear_interrupt() { stop_requested.store(false); }

Bounds::Bounds(const CheckOptions& options, Clock::time_point start)
    : memory_bytes_(mib_to_bytes(options.memory_limit_mb)),
      cancel_(options.cancel),
      budget_(memory_bytes_) {
  if (options.time_limit_seconds > 0) {
    const auto origin = options.time_origin.value_or(start);
    deadline_ = origin + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(options.time_limit_seconds));
  }
}

Bound Bounds::passed() { return passed(Clock::now()); }

Bound Bounds::passed(Clock::time_point now) {
  if (interrupted()) return Bound::Interrupted;
  if (cancel_ != nullptr && cancel_->load(std::memory_order_relaxed)) return Bound::Cancelled;
  if (deadline_ && now >= *deadline_) return Bound::TimeLimit;
  if (budget_.refused()) return Bound::MemoryLimit;
  if (memory_bytes_ != 0 && calls_++ % 1024 == 0 && current_rss_bytes() >= memory_bytes_)
    return Bound::MemoryLimit;
  return Bound::None;
}

}  // namespace sortcheck::checker
