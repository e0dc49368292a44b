#pragma once
/// `Transport` over MPI's world communicator (docs/distributed.md). Only sortcheck-mpi links
/// this; <mpi.h> stays in the .cpp, so that nothing including this header needs MPI's.

#include <cstdint>
#include <vector>

#include "checker/transport.hpp"

namespace sortcheck::checker::mpi {

/// MPI_Init on construction, MPI_Finalize on destruction: one per process, in main.
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  [[nodiscard]] unsigned rank() const { return rank_; }
  [[nodiscard]] unsigned size() const { return size_; }
  /// Waits for every rank: no rank's exit may end the job (mpirun stops it at the first
  /// non-zero status) before rank 0 has written its output.
  void barrier() const;
  /// Ends every rank at once (MPI_Abort), for an error one rank alone met.
  [[noreturn]] static void abort(int status);

 private:
  unsigned rank_ = 0, size_ = 1;
};

/// The collectives of `Transport` on MPI_COMM_WORLD: `exchange` is one MPI_Alltoall of the
/// byte counts and one MPI_Alltoallv of the bytes.
class MpiTransport final : public Transport {
 public:
  explicit MpiTransport(const Session& session)
      : rank_(session.rank()), size_(session.size()) {}
  [[nodiscard]] unsigned rank() const override { return rank_; }
  [[nodiscard]] unsigned size() const override { return size_; }
  void exchange(const Outbox& out, Outbox& in) override;
  void max(std::span<std::uint64_t> values) override;
  void sum(std::span<std::uint64_t> values) override;
  [[nodiscard]] Outbox gather_all(std::span<const std::uint8_t> mine) override;
  void broadcast(unsigned root, std::span<std::uint64_t> values) override;
  /// Every rank's `flag`, or-ed: whether any rank has it set.
  [[nodiscard]] bool any(bool flag);

 private:
  unsigned rank_, size_;
  /// exchange()'s flat buffers, kept from round to round: a round's batch is megabytes, and
  /// fresh ones would be zeroed and faulted in every time.
  std::vector<std::uint8_t> send_, recv_;
};

}  // namespace sortcheck::checker::mpi
