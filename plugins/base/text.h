// Small text helpers shared by scenario parsing and the command line.
#pragma once

#include <string>
#include <vector>

namespace gymsim {

std::vector<std::string> split(const std::string& s, char sep);
std::string trim(const std::string& s);

// Parses one finite number; throws std::invalid_argument("... 'text'") otherwise
// (NaN and infinities are refused).
double parse_number(const std::string& text);

// Parses "a,b,c" into finite numbers (throws on an empty item, junk or NaN).
std::vector<double> parse_numbers(const std::string& text);

}  // namespace gymsim
