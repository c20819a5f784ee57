// The tolerance audit (scripts/tolerance-audit.sh): included ahead of every test source when
// tests/CMakeLists.txt is configured with GYMSIM_TOLERANCE_AUDIT=ON, never otherwise. Each
// numeric comparison (EXPECT/ASSERT_NEAR, _LT, _LE, _GT, _GE) appends "file:line kind measured
// bound" to the file $GYMSIM_AUDIT_LOG before it asserts as usual: for NEAR the measured error
// |a - b| and the tolerance, for the others the two sides. The script folds the log into a
// table of each assertion's largest error against its bound.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <type_traits>

namespace gymsim::testing::audit {

inline void log(const char* file, int line, const char* kind, double measured, double bound) {
  const char* path = std::getenv("GYMSIM_AUDIT_LOG");
  if (path == nullptr) return;
  if (FILE* f = std::fopen(path, "a")) {  // one line per call: parallel tests append whole lines
    std::fprintf(f, "%s:%d %s %.6g %.6g\n", file, line, kind, measured, bound);
    std::fclose(f);
  }
}

inline void near(const char* file, int line, double a, double b, double tol) {
  log(file, line, "NEAR", std::abs(a - b), tol);
}

template <class A, class B>
void compare(const char* file, int line, const char* kind, const A& a, const B& b) {
  if constexpr (std::is_arithmetic_v<A> && std::is_arithmetic_v<B>)
    log(file, line, kind, double(a), double(b));
}

}  // namespace gymsim::testing::audit

// Each macro is gtest's own with a predicate formatter that logs what it is given: gtest
// evaluates each argument once, as without the audit, and no `if` is added around the assertion,
// so `<< message` streams and an ASSERT_ returns from the test as usual.
#define GYMSIM_AUDIT_NEAR_FORMAT                                                                 \
  [](const char* a_text, const char* b_text, const char* t_text, double a_value, double b_value, \
     double t_value) {                                                                           \
    ::gymsim::testing::audit::near(__FILE__, __LINE__, a_value, b_value, t_value);               \
    return ::testing::internal::DoubleNearPredFormat(a_text, b_text, t_text, a_value, b_value,   \
                                                     t_value);                                   \
  }
#define GYMSIM_AUDIT_COMPARE_FORMAT(kind, helper)                                        \
  [](const char* a_text, const char* b_text, const auto& a_value, const auto& b_value) { \
    ::gymsim::testing::audit::compare(__FILE__, __LINE__, kind, a_value, b_value);       \
    return ::testing::internal::helper(a_text, b_text, a_value, b_value);                \
  }

#undef EXPECT_NEAR
#undef ASSERT_NEAR
#undef EXPECT_LT
#undef EXPECT_LE
#undef EXPECT_GT
#undef EXPECT_GE
#undef ASSERT_LT
#undef ASSERT_LE
#undef ASSERT_GT
#undef ASSERT_GE
#define EXPECT_NEAR(a, b, t) EXPECT_PRED_FORMAT3(GYMSIM_AUDIT_NEAR_FORMAT, a, b, t)
#define ASSERT_NEAR(a, b, t) ASSERT_PRED_FORMAT3(GYMSIM_AUDIT_NEAR_FORMAT, a, b, t)
#define EXPECT_LT(a, b) EXPECT_PRED_FORMAT2(GYMSIM_AUDIT_COMPARE_FORMAT("LT", CmpHelperLT), a, b)
#define EXPECT_LE(a, b) EXPECT_PRED_FORMAT2(GYMSIM_AUDIT_COMPARE_FORMAT("LE", CmpHelperLE), a, b)
#define EXPECT_GT(a, b) EXPECT_PRED_FORMAT2(GYMSIM_AUDIT_COMPARE_FORMAT("GT", CmpHelperGT), a, b)
#define EXPECT_GE(a, b) EXPECT_PRED_FORMAT2(GYMSIM_AUDIT_COMPARE_FORMAT("GE", CmpHelperGE), a, b)
#define ASSERT_LT(a, b) ASSERT_PRED_FORMAT2(GYMSIM_AUDIT_COMPARE_FORMAT("LT", CmpHelperLT), a, b)
#define ASSERT_LE(a, b) ASSERT_PRED_FORMAT2(GYMSIM_AUDIT_COMPARE_FORMAT("LE", CmpHelperLE), a, b)
#define ASSERT_GT(a, b) ASSERT_PRED_FORMAT2(GYMSIM_AUDIT_COMPARE_FORMAT("GT", CmpHelperGT), a, b)
#define ASSERT_GE(a, b) ASSERT_PRED_FORMAT2(GYMSIM_AUDIT_COMPARE_FORMAT("GE", CmpHelperGE), a, b)
