#pragma once
/// The statistics `simulate` prints for Lin & Hsu §5's comparisons: a binomial proportion
/// with its Wilson interval (how often cases deadlock), and paired differences of two
/// strategy sets on the same cases, drawn with common random numbers (docs/simulation.md
/// "Comparing strategy sets").

#include <cstdint>

namespace sortcheck::cli {

/// A two-sided 95% interval.
struct Interval {
  double low = 0, high = 0;
};

/// `part` of `whole` in percent; 0 of nothing.
[[nodiscard]] inline double percent(std::uint64_t part, std::uint64_t whole) {
  return whole == 0 ? 0.0 : 100.0 * static_cast<double>(part) / static_cast<double>(whole);
}

/// Wilson's score interval for `hits` of `trials` (Wilson 1927); [0, 1] for no trials.
[[nodiscard]] Interval wilson_interval(std::uint64_t hits, std::uint64_t trials);

/// Paired differences `b - a` of one quantity on the same cases, in percent of `a`, summed
/// as the cases end (constant memory).
class PairedDifferences {
 public:
  void add(double a, double b);

  [[nodiscard]] std::uint64_t cases() const { return n_; }
  [[nodiscard]] std::uint64_t equal() const { return equal_; }
  [[nodiscard]] std::uint64_t b_less() const { return b_less_; }  ///< b smaller: b faster.
  [[nodiscard]] std::uint64_t b_more() const { return b_more_; }
  /// Mean of (b - a) / a, in percent.
  [[nodiscard]] double mean_percent() const;
  [[nodiscard]] double sd_percent() const;
  /// Student's t interval of the mean (Welford's sums); the mean itself with one case.
  [[nodiscard]] Interval mean_interval() const;
  /// Cases a paired test needs to tell a mean difference of `delta` percent from none at the
  /// 5% level with 80% power, at the spread seen here: ((z_.975 + z_.8) sd / delta)^2.
  [[nodiscard]] std::uint64_t cases_to_resolve(double delta) const;

 private:
  std::uint64_t n_ = 0, equal_ = 0, b_less_ = 0, b_more_ = 0;
  double mean_ = 0, m2_ = 0;  ///< Welford's running mean and sum of squared deviations.
};

}  // namespace sortcheck::cli
