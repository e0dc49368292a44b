#pragma once
/// Independent jobs on a few threads, with results that do not depend on the thread count:
/// what `sweep` and `simulate` run their checks and runs on.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

#include "checker/bounds.hpp"

namespace sortcheck::cli {

/// Worker threads for `requested` (0 = every core), never more than `jobs` (at least one).
[[nodiscard]] inline unsigned worker_count(unsigned requested, std::size_t jobs) {
  const unsigned wanted =
      requested != 0 ? requested : std::max(1u, std::thread::hardware_concurrency());
  return static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(wanted, jobs)));
}

/// `job(j)` for every j < jobs on `threads` threads (this one among them), each taking the
/// next j in turn, keeping nothing: what is made of a job is the job's to keep (a sweep
/// tallies as it goes, so that its memory does not grow with the jobs). The first
/// exception a job throws stops the others and is rethrown.
template <class Job>
void for_jobs(std::uint64_t jobs, unsigned threads, Job job) {
  std::atomic<std::uint64_t> next = 0;
  std::atomic<bool> stop = false;
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&] {
    // An interrupt (SIGINT, SIGTERM) stops the taking of jobs; those running end as they do.
    for (std::uint64_t j; !stop && !checker::interrupted() && (j = next++) < jobs;) {
      try {
        job(j);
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
}

/// for_jobs with the results kept by j, so that what is made of them does not depend on
/// the order they finish in.
template <class Job>
[[nodiscard]] auto map_jobs(std::size_t jobs, unsigned threads, Job job)
    -> std::vector<std::invoke_result_t<Job&, std::size_t>> {
  std::vector<std::invoke_result_t<Job&, std::size_t>> results(jobs);
  for_jobs(jobs, threads, [&](std::uint64_t j) { results[j] = job(static_cast<std::size_t>(j)); });
  return results;
}

}  // namespace sortcheck::cli
