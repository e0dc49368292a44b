#pragma once
/// The `sweep` command: every scenario of a family under every strategy set and property,
/// summarised as a matrix (docs/cli-extensions.md "Families").

#include <iosfwd>
#include <string>

namespace sortcheck::cli {

struct SweepRequest {
  std::string family;
  std::string out_dir = "sweep-out";  ///< Where the smallest failing scenarios are written.
  bool json = false;
  bool progress = true;
};

/// Exit status as `check`: 0 all hold, 1 some cell violated, 3 some incomplete, 2 bad input.
[[nodiscard]] int run_sweep(const SweepRequest& request, std::ostream& out, std::ostream& err);

}  // namespace sortcheck::cli
