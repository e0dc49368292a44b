#pragma once
/// What the distributed search (checker/distributed_explorer.hpp) needs of the processes it
/// runs on: ranks 0..size()-1 and a few collective operations. checker/mpi/ implements it
/// with MPI; `LocalTransport` is the one-rank case, for tests without MPI.
///
/// Every operation is collective: each rank calls it, in the same order, with arguments
/// of the same shape.

#include <cstdint>
#include <span>
#include <vector>

namespace sortcheck::checker {

/// Bytes bound for one rank each.
using Outbox = std::vector<std::vector<std::uint8_t>>;

class Transport {
 public:
  virtual ~Transport() = default;
  [[nodiscard]] virtual unsigned rank() const = 0;
  [[nodiscard]] virtual unsigned size() const = 0;
  /// Sends `out[r]` to rank r, for every r (`out` has size() entries), and fills `in[r]`
  /// with what rank r sent this one.
  virtual void exchange(const Outbox& out, Outbox& in) = 0;
  /// Element-wise over every rank, in place: the maximum, or the sum.
  virtual void max(std::span<std::uint64_t> values) = 0;
  virtual void sum(std::span<std::uint64_t> values) = 0;
  /// Every rank's `mine`, by rank.
  [[nodiscard]] virtual Outbox gather_all(std::span<const std::uint8_t> mine) = 0;
  /// Rank `root`'s `values`, on every rank (the same length everywhere).
  virtual void broadcast(unsigned root, std::span<std::uint64_t> values) = 0;
};

/// One rank: every operation is the identity.
class LocalTransport final : public Transport {
 public:
  [[nodiscard]] unsigned rank() const override { return 0; }
  [[nodiscard]] unsigned size() const override { return 1; }
  void exchange(const Outbox& out, Outbox& in) override { in = out; }
  void max(std::span<std::uint64_t>) override {}
  void sum(std::span<std::uint64_t>) override {}
  [[nodiscard]] Outbox gather_all(std::span<const std::uint8_t> mine) override {
    return {std::vector<std::uint8_t>(mine.begin(), mine.end())};
  }
  void broadcast(unsigned, std::span<std::uint64_t>) override {}
};

}  // namespace sortcheck::checker
