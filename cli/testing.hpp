#pragma once
/// GoogleTest helpers for testing strategy sets (docs/api.md):
///
///     EXPECT_TRUE(sortcheck::testing::holds(check));      // prints the trace on failure
///     EXPECT_TRUE(sortcheck::testing::violates(check, "stuck"));
///     SORTCHECK_EXPECT_HOLDS(check);
///
/// Include it only in a test that links GoogleTest.

#include <gtest/gtest.h>

#include <string>

#include "cli/api.hpp"

namespace sortcheck::testing {

/// Success if every checked property holds on the whole reachable space; else a failure
/// that carries the readable counterexample (or says which bound stopped the search).
[[nodiscard]] inline ::testing::AssertionResult holds(const Check& c) {
  const Report r = check(c);
  if (r.verdict == Verdict::Holds) return ::testing::AssertionSuccess() << r.summary;
  return ::testing::AssertionFailure() << r.summary << "\n" << r.trace;
}

/// Success if `property` (a group, e.g. "stuck", or a rule's name) is the one violated.
[[nodiscard]] inline ::testing::AssertionResult violates(const Check& c,
                                                         const std::string& property) {
  const Report r = check(c);
  if (r.verdict == Verdict::Violated &&
      (r.property == property || r.property.rfind(property + "_", 0) == 0))
    return ::testing::AssertionSuccess() << r.summary;
  return ::testing::AssertionFailure()
         << "expected " << property << " violated; " << r.summary << "\n"
         << r.trace;
}

}  // namespace sortcheck::testing

#define SORTCHECK_EXPECT_HOLDS(check) EXPECT_TRUE(::sortcheck::testing::holds(check))
#define SORTCHECK_ASSERT_HOLDS(check) ASSERT_TRUE(::sortcheck::testing::holds(check))
