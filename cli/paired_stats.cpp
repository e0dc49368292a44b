#include "cli/paired_stats.hpp"

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>

namespace sortcheck::cli {

namespace {

[[nodiscard]] double normal_quantile(double p) {
  return boost::math::quantile(boost::math::normal_distribution<double>(), p);
}

}  // namespace

Interval wilson_interval(std::uint64_t hits, std::uint64_t trials) {
  if (trials == 0) return {0, 1};
  const double z = normal_quantile(0.975);
  const auto n = static_cast<double>(trials);
  const double p = static_cast<double>(hits) / n;
  const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
  const double half = z / (1 + z * z / n) * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

void PairedDifferences::add(double a, double b) {
  if (b == a)
    ++equal_;
  else if (b < a)
    ++b_less_;
  else
    ++b_more_;
  const double d = a == 0 ? 0 : 100 * (b - a) / a;
  ++n_;
  const double delta = d - mean_;
  mean_ += delta / static_cast<double>(n_);
  m2_ += delta * (d - mean_);
}

double PairedDifferences::mean_percent() const { return mean_; }

double PairedDifferences::sd_percent() const {
  return n_ > 1 ? std::sqrt(m2_ / static_cast<double>(n_ - 1)) : 0;
}

Interval PairedDifferences::mean_interval() const {
  if (n_ < 2) return {mean_, mean_};
  const boost::math::students_t_distribution<double> t(static_cast<double>(n_ - 1));
  const double half =
      boost::math::quantile(t, 0.975) * sd_percent() / std::sqrt(static_cast<double>(n_));
  return {mean_ - half, mean_ + half};
}

std::uint64_t PairedDifferences::cases_to_resolve(double delta) const {
  const double z = normal_quantile(0.975) + normal_quantile(0.8);
  const double n = std::pow(z * sd_percent() / delta, 2);
  return static_cast<std::uint64_t>(std::ceil(std::max(n, 2.0)));
}

}  // namespace sortcheck::cli
