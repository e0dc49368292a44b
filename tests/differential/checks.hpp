#pragma once
/// What the differential test and the readings' audit both ask of a search's result.

#include <cstdint>
#include <string>

#include "checker/explorer.hpp"
#include "model/object_sorting_model.hpp"

namespace sortcheck::differential {

/// The environment variable `name` as a number, else `fallback`.
[[nodiscard]] std::uint64_t env_number(const char* name, std::uint64_t fallback);

/// A search that ran to its end: holds, or violated termination (judged on the whole graph).
[[nodiscard]] bool complete(const checker::CheckResult& r);

/// Why the counterexample of `r` is not one on `m`, or "".
[[nodiscard]] std::string counterexample_error(const model::ObjectSortingModel& m,
                                               const checker::CheckResult& r);

}  // namespace sortcheck::differential
