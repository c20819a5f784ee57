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

template <class A, class B, class T>
bool near(const char* file, int line, const A& a, const B& b, const T& tol) {
  log(file, line, "NEAR", std::abs(double(a) - double(b)), double(tol));
  return false;
}

template <class A, class B>
bool compare(const char* file, int line, const char* kind, const A& a, const B& b) {
  if constexpr (std::is_arithmetic_v<A> && std::is_arithmetic_v<B>)
    log(file, line, kind, double(a), double(b));
  return false;
}

}  // namespace gymsim::testing::audit

// Each macro logs, then is gtest's own (the else branch); the blocker keeps a caller's
// `if (...) EXPECT_...; else ...` meaning what it says, and `<< message` still streams.
#define GYMSIM_AUDIT_NEAR(a, b, t)                                       \
  GTEST_AMBIGUOUS_ELSE_BLOCKER_                                          \
  if (::gymsim::testing::audit::near(__FILE__, __LINE__, (a), (b), (t))) \
    ;                                                                    \
  else
#define GYMSIM_AUDIT_COMPARE(kind, a, b)                                     \
  GTEST_AMBIGUOUS_ELSE_BLOCKER_                                              \
  if (::gymsim::testing::audit::compare(__FILE__, __LINE__, kind, (a), (b))) \
    ;                                                                        \
  else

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
#define EXPECT_NEAR(a, b, t) \
  GYMSIM_AUDIT_NEAR(a, b, t) \
  EXPECT_PRED_FORMAT3(::testing::internal::DoubleNearPredFormat, a, b, t)
#define ASSERT_NEAR(a, b, t) \
  GYMSIM_AUDIT_NEAR(a, b, t) \
  ASSERT_PRED_FORMAT3(::testing::internal::DoubleNearPredFormat, a, b, t)
#define EXPECT_LT(a, b) \
  GYMSIM_AUDIT_COMPARE("LT", a, b) EXPECT_PRED_FORMAT2(::testing::internal::CmpHelperLT, a, b)
#define EXPECT_LE(a, b) \
  GYMSIM_AUDIT_COMPARE("LE", a, b) EXPECT_PRED_FORMAT2(::testing::internal::CmpHelperLE, a, b)
#define EXPECT_GT(a, b) \
  GYMSIM_AUDIT_COMPARE("GT", a, b) EXPECT_PRED_FORMAT2(::testing::internal::CmpHelperGT, a, b)
#define EXPECT_GE(a, b) \
  GYMSIM_AUDIT_COMPARE("GE", a, b) EXPECT_PRED_FORMAT2(::testing::internal::CmpHelperGE, a, b)
#define ASSERT_LT(a, b) \
  GYMSIM_AUDIT_COMPARE("LT", a, b) ASSERT_PRED_FORMAT2(::testing::internal::CmpHelperLT, a, b)
#define ASSERT_LE(a, b) \
  GYMSIM_AUDIT_COMPARE("LE", a, b) ASSERT_PRED_FORMAT2(::testing::internal::CmpHelperLE, a, b)
#define ASSERT_GT(a, b) \
  GYMSIM_AUDIT_COMPARE("GT", a, b) ASSERT_PRED_FORMAT2(::testing::internal::CmpHelperGT, a, b)
#define ASSERT_GE(a, b) \
  GYMSIM_AUDIT_COMPARE("GE", a, b) ASSERT_PRED_FORMAT2(::testing::internal::CmpHelperGE, a, b)
