// The tolerance audit's logging (tests/support/tolerance_audit.h, scripts/tolerance-audit.sh):
// with GYMSIM_AUDIT_LOG set, each numeric assertion appends its measured error or sides and its
// bound, evaluates its arguments once, and still asserts as gtest does. Compiled in every build,
// so the header cannot break unnoticed in the audit builds that use it everywhere.
#include "tests/support/tolerance_audit.h"

#include <gtest/gtest-spi.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/temp_dir.h"

namespace gymsim {
namespace {

TEST(ToleranceAudit, EachAssertionLogsItsValuesOnceAndStillAsserts) {
  const testing::TempDir dir;
  const std::string log = (dir / "audit.log").string();
  ASSERT_EQ(::setenv("GYMSIM_AUDIT_LOG", log.c_str(), 1), 0);
  int calls = 0;
  auto half = [&] {
    ++calls;
    return 0.5;
  };
  EXPECT_NEAR(half(), 0.5 + 1e-12, 1e-9);
  EXPECT_LT(half(), 2.0) << "a message still streams";
  ASSERT_GE(half(), 0.25);
  EXPECT_NONFATAL_FAILURE(EXPECT_LT(3.0, 2.0), "3.0");  // a failure is still one
  ::unsetenv("GYMSIM_AUDIT_LOG");
  EXPECT_LE(half(), 1.0);  // not logged: no log file named
  EXPECT_EQ(calls, 4);
  std::ifstream f(log);
  std::stringstream all;
  all << f.rdbuf();
  std::istringstream lines(all.str());
  std::string where, kind;
  double measured = 0, bound = 0;
  std::vector<std::string> kinds;
  std::vector<double> values;
  while (lines >> where >> kind >> measured >> bound) {
    EXPECT_NE(where.find("tolerance_audit_test.cc:"), std::string::npos) << where;
    kinds.push_back(kind);
    values.push_back(measured);
    values.push_back(bound);
  }
  ASSERT_EQ(kinds, (std::vector<std::string>{"NEAR", "LT", "GE", "LT"}));
  // |a - b| of the NEAR: 0.5 + 1e-12 is a double within half its spacing (5.6e-17) of it
  EXPECT_NEAR(values[0], 1e-12, 1e-16);
  EXPECT_EQ(values[1], 1e-9);
  EXPECT_EQ(values[2], 0.5);
  EXPECT_EQ(values[3], 2.0);
  EXPECT_EQ(values[6], 3.0);
}

}  // namespace
}  // namespace gymsim
