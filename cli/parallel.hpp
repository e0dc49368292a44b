#pragma once
/// Independent jobs on a few threads, with results that do not depend on the thread count:
/// what `sweep` and `simulate` run their checks and runs on.

#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace sortcheck::cli {

/// Worker threads for `requested` (0 = every core), never more than `jobs` (at least one).
[[nodiscard]] inline unsigned worker_count(unsigned requested, std::size_t jobs) {
  const unsigned wanted =
      requested != 0 ? requested : std::max(1u, std::thread::hardware_concurrency());
  return static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(wanted, jobs)));
}

/// `job(j)` for every j < jobs on `threads` threads (this one among them), each taking the
/// next j in turn; the results are kept by j, so what is made of them does not depend on
/// the order they finish in. The first exception a job throws stops the others and is
/// rethrown.
template <class Job>
[[nodiscard]] auto map_jobs(std::size_t jobs, unsigned threads, Job job)
    -> std::vector<std::invoke_result_t<Job&, std::size_t>> {
  std::vector<std::invoke_result_t<Job&, std::size_t>> results(jobs);
  std::atomic<std::size_t> next = 0;
  std::atomic<bool> stop = false;
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&] {
    for (std::size_t j; !stop && (j = next++) < jobs;) {
      try {
        results[j] = job(j);
      } catch (...) {
        const std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
        stop = true;
      }
    }
  };
  {
    std::vector<std::jthread> pool;
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
    work();  // The pool joins at the end of the block.
  }
  if (error) std::rethrow_exception(error);
  return results;
}

}  // namespace sortcheck::cli
