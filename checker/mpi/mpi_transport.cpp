#include "checker/mpi/mpi_transport.hpp"

#include <mpi.h>

#include <algorithm>
#include <climits>
#include <cstdlib>
#include <numeric>
#include <stdexcept>
#include <string>

namespace sortcheck::checker::mpi {

namespace {

/// MPI counts are ints: a byte count past INT_MAX is refused, never wrapped. The search
/// keeps its batches far below (checker/distributed_explorer.hpp).
int count_of(std::size_t n) {
  if (n > static_cast<std::size_t>(INT_MAX))
    throw std::length_error("sortcheck-mpi: one exchange over 2 GiB");
  return static_cast<int>(n);
}

void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string("sortcheck-mpi: ") + what);
}

}  // namespace

Session::Session(int& argc, char**& argv) {
  check(MPI_Init(&argc, &argv), "MPI_Init failed");
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  rank_ = static_cast<unsigned>(rank);
  size_ = static_cast<unsigned>(size);
}

Session::~Session() { MPI_Finalize(); }

void Session::barrier() const { MPI_Barrier(MPI_COMM_WORLD); }

void Session::abort(int status) {
  MPI_Abort(MPI_COMM_WORLD, status);
  std::abort();  // MPI_Abort does not return; this says so to the compiler.
}

void MpiTransport::exchange(const Outbox& out, Outbox& in) {
  const int n = static_cast<int>(size_);
  std::vector<int> send_counts(size_), recv_counts(size_), send_displs(size_),
      recv_displs(size_);
  std::size_t send_total = 0;
  for (unsigned r = 0; r < size_; ++r) {
    send_displs[r] = count_of(send_total);
    send_counts[r] = count_of(out[r].size());
    send_total += out[r].size();
  }
  count_of(send_total);
  check(MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT,
                     MPI_COMM_WORLD),
        "MPI_Alltoall failed");
  std::size_t recv_total = 0;
  for (unsigned r = 0; r < size_; ++r) {
    recv_displs[r] = count_of(recv_total);
    recv_total += static_cast<std::size_t>(recv_counts[r]);
  }
  count_of(recv_total);
  // Grown, never shrunk: resize() zeroes only what is new.
  if (send_.size() < send_total) send_.resize(send_total);
  if (recv_.size() < recv_total) recv_.resize(recv_total);
  for (unsigned r = 0; r < size_; ++r)
    std::copy(out[r].begin(), out[r].end(), send_.begin() + send_displs[r]);
  check(MPI_Alltoallv(send_.data(), send_counts.data(), send_displs.data(), MPI_BYTE,
                      recv_.data(), recv_counts.data(), recv_displs.data(), MPI_BYTE,
                      MPI_COMM_WORLD),
        "MPI_Alltoallv failed");
  in.resize(size_);
  for (int r = 0; r < n; ++r)
    in[r].assign(recv_.begin() + recv_displs[r],
                 recv_.begin() + recv_displs[r] + recv_counts[r]);
}

void MpiTransport::max(std::span<std::uint64_t> values) {
  check(MPI_Allreduce(MPI_IN_PLACE, values.data(), count_of(values.size()), MPI_UINT64_T, MPI_MAX,
                      MPI_COMM_WORLD),
        "MPI_Allreduce failed");
}

void MpiTransport::sum(std::span<std::uint64_t> values) {
  check(MPI_Allreduce(MPI_IN_PLACE, values.data(), count_of(values.size()), MPI_UINT64_T, MPI_SUM,
                      MPI_COMM_WORLD),
        "MPI_Allreduce failed");
}

Outbox MpiTransport::gather_all(std::span<const std::uint8_t> mine) {
  const int n = static_cast<int>(size_);
  int count = count_of(mine.size());
  std::vector<int> counts(size_), displs(size_);
  check(MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD),
        "MPI_Allgather failed");
  std::size_t total = 0;
  for (int r = 0; r < n; ++r) {
    displs[r] = count_of(total);
    total += static_cast<std::size_t>(counts[r]);
  }
  std::vector<std::uint8_t> all(total);
  check(MPI_Allgatherv(mine.data(), count, MPI_BYTE, all.data(), counts.data(), displs.data(),
                       MPI_BYTE, MPI_COMM_WORLD),
        "MPI_Allgatherv failed");
  Outbox by_rank(size_);
  for (int r = 0; r < n; ++r)
    by_rank[r].assign(all.begin() + displs[r], all.begin() + displs[r] + counts[r]);
  return by_rank;
}

void MpiTransport::broadcast(unsigned root, std::span<std::uint64_t> values) {
  check(MPI_Bcast(values.data(), count_of(values.size()), MPI_UINT64_T, static_cast<int>(root),
                  MPI_COMM_WORLD),
        "MPI_Bcast failed");
}

bool MpiTransport::any(bool flag) {
  std::uint64_t v = flag ? 1 : 0;
  max(std::span(&v, 1));
  return v != 0;
}

}  // namespace sortcheck::checker::mpi
