// The check macros of errors.hpp: argument checks throw InvalidInput, invariant
// checks std::logic_error naming where, debug-only checks vanish with NDEBUG.
#include <gtest/gtest.h>

#include "systole/errors.hpp"

TEST(Errors, ArgumentChecksThrowInvalidInputWithTheMessage) {
  auto check = [](int v) { SYSTOLE_CHECK_ARGUMENT(v >= 0, "vertex " + std::to_string(v) + " does not exist"); };
  EXPECT_NO_THROW(check(3));
  try {
    check(-2);
    FAIL() << "no throw";
  } catch (const systole::InvalidInput& e) {
    EXPECT_STREQ(e.what(), "vertex -2 does not exist");
  }
}

TEST(Errors, AssertionsNameTheCheckAndWhere) {
  try {
    const int faces = 0;
    SYSTOLE_ASSERT(faces > 0, "face count of mesh 7");
    FAIL() << "no throw";
  } catch (const std::logic_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("test_errors.cpp:"), std::string::npos) << what;
    EXPECT_NE(what.find("faces > 0 failed"), std::string::npos) << what;
    EXPECT_NE(what.find("face count of mesh 7"), std::string::npos) << what;
  }
}

TEST(Errors, DebugAssertionsAreNotEvaluatedWithNdebug) {
  int evaluated = 0;
  SYSTOLE_DEBUG_ASSERT((++evaluated, true), "");
#ifdef NDEBUG
  EXPECT_EQ(evaluated, 0);
#else
  EXPECT_EQ(evaluated, 1);
#endif
}
