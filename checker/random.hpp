#pragma once
/// Seeded randomness for random runs (checker/simulator.hpp): the same seed gives the same
/// draws with every standard library, so a run is reproduced from its seed alone.

#include <cstdint>
#include <random>

namespace sortcheck::checker {

/// A seeded source of uniform draws. std::mt19937_64 and std::seed_seq are specified to the
/// bit by the standard; std::uniform_int_distribution is not, so `below` maps the engine's
/// output itself (Lemire's multiply-and-reject).
class Random {
  __extension__ using Wide = unsigned __int128;  // GCC and Clang; `__extension__`: not ISO.

 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  /// The stream of run `index` of a simulation seeded with `seed`: independent of how the
  /// runs are split over threads.
  Random(std::uint64_t seed, std::uint64_t index) : engine_(seeded(seed, index)) {}

  /// Uniform in [0, n); n > 0.
  [[nodiscard]] std::uint64_t below(std::uint64_t n) {
    // Lemire, "Fast random integer generation in an interval" (2019): unbiased.
    Wide m = static_cast<Wide>(engine_()) * n;
    auto low = static_cast<std::uint64_t>(m);
    if (low < n) {
      const std::uint64_t threshold = -n % n;
      while (low < threshold) {
        m = static_cast<Wide>(engine_()) * n;
        low = static_cast<std::uint64_t>(m);
      }
    }
    return static_cast<std::uint64_t>(m >> 64);
  }
  /// Uniform in [lo, hi]; lo <= hi.
  [[nodiscard]] std::int64_t between(std::int64_t lo, std::int64_t hi) {
    return lo + static_cast<std::int64_t>(below(static_cast<std::uint64_t>(hi - lo) + 1));
  }
  /// True with probability num / den.
  [[nodiscard]] bool chance(std::uint64_t num, std::uint64_t den) { return below(den) < num; }

 private:
  [[nodiscard]] static std::mt19937_64 seeded(std::uint64_t seed, std::uint64_t index) {
    std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                      static_cast<std::uint32_t>(index), static_cast<std::uint32_t>(index >> 32)};
    return std::mt19937_64(seq);
  }
  std::mt19937_64 engine_;
};

}  // namespace sortcheck::checker
