// How the tests read the figures the docs state (tests/support/doc_figures.h): numbers as the
// pages write them, and a table's cell by its row and its column's header.
#include "tests/support/doc_figures.h"

#include <gtest/gtest-spi.h>

namespace gymsim::testing {
namespace {

TEST(DocFigures, NumbersAreReadAsWritten) {
  const Figure f = numbers_of(
      "(6.6945, \u22120.3835) -3 2.9-3.2 s 129.13\u2013129.84 s 1.48e11 76.2k 12/12<!--fig:x.y-->");
  const std::vector<double> values = {6.6945, -0.3835, -3,     2.9,  3.2, 129.13,
                                      129.84, 1.48e11, 76200., 12.0, 12.0};
  const std::vector<double> units = {1e-4, 1e-4, 1, 0.1, 0.1, 0.01, 0.01, 1e9, 100, 1, 1};
  ASSERT_EQ(f.values.size(), values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    EXPECT_NEAR(f.values[i], values[i], 1e-12 * std::abs(values[i])) << i;  // parsing's rounding
    EXPECT_NEAR(f.units[i], units[i], 1e-12 * units[i]) << i;
  }
}

TEST(DocFigures, ADigitOffFailsAndATieEitherWayPasses) {
  const Figure f = numbers_of("47.7 s");
  expect_digits(f, {47.65 - 2e-11}, "a tie");  // either rounding of a tie is right
  expect_digits(f, {47.74}, "within half a unit");
  EXPECT_NONFATAL_FAILURE((expect_digits(numbers_of("47.7 s"), {47.76}, "off")), "off [0]");
  // a count of numbers other than the page's is fatal (ASSERT_EQ in expect_digits)
  EXPECT_FATAL_FAILURE((expect_digits(numbers_of("47.7 s"), {47.7, 1.0}, "count")), "count");
}

TEST(DocFigures, ACellIsFoundByItsRowAndItsColumnsHeader) {
  // docs/composite.md's table of runs: the Acrobot of Fig. 7 at Theta = 3.0
  const Figure f = table_cell("docs/composite.md", "Acrobot, \u0398 = 3.0", "max \\|u\\|");
  ASSERT_EQ(f.values.size(), 1u);
  EXPECT_EQ(f.values[0], figure("acrobot.max_u").values[0]);  // the cell's marked figure
  EXPECT_NONFATAL_FAILURE(table_cell("docs/composite.md", "no such row", "max \\|u\\|"),
                          "no table row");
}

}  // namespace
}  // namespace gymsim::testing
