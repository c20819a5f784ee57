// The figures the docs state, read where they are written, for the tests that compute them:
// a row of docs/figures.md (expect_figure) or a cell of a table of measured runs in a page of
// docs/ (expect_table_cell). Standard C++ and gtest only, so that a test linked to the
// installed library alone (tests/embed) reads them too.
#pragma once

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace gymsim::testing {

// The numbers of a row of docs/figures.md, the one place a figure the docs state is written:
// "| `case1.time` | 86.6 s | ..." gives {86.6}, its last digit worth 0.1; "(4.5568, 8.8701,
// −6.8868)" three numbers. A test that computes the figure checks it against this (expect_figure),
// so a change of the code or of a definition fails there instead of leaving the docs stale.
struct Figure {
  std::vector<double> values;
  std::vector<double> units;  // the value of each number's last digit as written: its rounding
};

// the numbers of a cell as written, figures' markers left out: "−0.0494" (U+2212) and "-3" are
// negative, the "-" of "2.9-3.2" is a range's; "1.48e11" and "76.2k" are one number each
inline Figure numbers_of(std::string cell) {
  cell = std::regex_replace(cell, std::regex("<!--.*?-->"), "");
  for (size_t at; (at = cell.find("\u2212")) != std::string::npos;) cell.replace(at, 3, "-");
  Figure fig;
  const std::regex number(R"(([0-9]+)(\.([0-9]+))?([eE]([-+]?[0-9]+))?(k?))");
  for (std::sregex_iterator m(cell.begin(), cell.end(), number), end; m != end; ++m) {
    const size_t at = static_cast<size_t>(m->position());
    const bool negative = at > 0 && cell[at - 1] == '-' &&
                          (at == 1 || !std::isdigit(static_cast<unsigned char>(cell[at - 2])));
    const int exponent = (*m)[5].matched ? std::stoi((*m)[5].str()) : 0;
    const double scale = (*m)[6].length() > 0 ? 1e3 : 1.0;
    const double mantissa = std::stod((*m)[1].str() + (*m)[2].str());
    fig.values.push_back((negative ? -1 : 1) * mantissa * std::pow(10.0, exponent) * scale);
    fig.units.push_back(std::pow(10.0, exponent - int((*m)[3].length())) * scale);
  }
  return fig;
}

// a markdown table row's cells, the outer bars dropped and each cell trimmed
inline std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '|' && line[i - 1] != '\\') {
      const size_t a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
      cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  return cells;
}

inline Figure figure(const std::string& id) {
  std::ifstream f(std::string(GYMSIM_MODELS_DIR) + "/../docs/figures.md");
  for (std::string line; std::getline(f, line);) {
    const std::vector<std::string> cells = cells_of(line);
    if (cells.size() > 1 && cells[0] == "`" + id + "`") return numbers_of(cells[1]);
  }
  ADD_FAILURE() << "docs/figures.md has no row " << id;
  return {};
}

// The numbers of one cell of a table of measured runs in a page of docs/ (docs/composite.md's,
// say): the row whose first cell is `row`, the column whose header is `column`. The page is
// then the one place its figures are written, and the test that computes them checks them.
inline Figure table_cell(const std::string& page, const std::string& row,
                         const std::string& column) {
  std::ifstream f(std::string(GYMSIM_MODELS_DIR) + "/../" + page);
  std::vector<std::string> header, previous;
  for (std::string line; std::getline(f, line);) {
    if (line.rfind("|", 0) != 0) {
      previous.clear();
      continue;
    }
    if (std::regex_search(line, std::regex(R"(^\|\s*:?-{3,})")))
      header = previous;  // the line above a rule is the header
    const std::vector<std::string> cells = cells_of(line);
    previous = cells;
    if (cells.empty() || cells[0] != row) continue;
    for (size_t i = 0; i < header.size() && i < cells.size(); ++i)
      if (header[i] == column) return numbers_of(cells[i]);
    ADD_FAILURE() << page << ": row " << row << " has no column " << column;
    return {};
  }
  ADD_FAILURE() << page << " has no table row " << row;
  return {};
}

// `computed` rounds to the figure's i-th number as the docs write it: within half a unit of its
// last digit. A time on the step grid can sit on a tie (47.65 s summed as 47.64999999998), which
// either rounding writes correctly; 1e-9 of the value is that sum's room.
inline void expect_digits(const Figure& fig, const std::vector<double>& computed,
                          const std::string& what) {
  ASSERT_EQ(fig.values.size(), computed.size()) << what;
  for (size_t i = 0; i < computed.size(); ++i) {
    const double half_unit = 0.5 * fig.units[i];
    EXPECT_LE(std::abs(computed[i] - fig.values[i]), half_unit + 1e-9 * std::abs(fig.values[i]))
        << what << " [" << i << "]: " << fig.values[i] << ", the code gives " << computed[i];
  }
}

inline void expect_figure(const std::string& id, const std::vector<double>& computed) {
  expect_digits(figure(id), computed, "docs/figures.md " + id);
}

inline void expect_table_cell(const std::string& page, const std::string& row,
                              const std::string& column, const std::vector<double>& computed) {
  expect_digits(table_cell(page, row, column), computed, page + ", " + row + ", " + column);
}

}  // namespace gymsim::testing
