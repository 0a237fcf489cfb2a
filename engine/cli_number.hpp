// Numeric flags of every subcommand, read by the base module's one number reader: a CLI11
// transform that refuses what base::parse_real / parse_unsigned refuse, in their wording, and
// hands CLI11 a canonical spelling of the value (so CLI11's own conversion, which would read "010"
// as octal or round through long double, never sees user text).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

namespace hysim::engine {

//! A finite decimal real in [lo, hi] (`unit` is shown in the allowed range, e.g. "mm").
CLI::Validator real_in(double lo, double hi, const std::string& unit = "");
//! One of the listed reals (e.g. the lens angles 0, 12, 30).
CLI::Validator real_of(std::initializer_list<double> values, const std::string& unit = "");
//! A decimal unsigned integer in [lo, hi].
CLI::Validator integer_in(std::uint64_t lo, std::uint64_t hi);

//! "lo to hi unit", as every range is shown.
std::string range_text(double lo, double hi, const std::string& unit = "");

//! For every option of the parsed subcommands that takes a value and was given an empty one
//! (`--seed ""`), the one-line error; empty when there is none. An empty value is never a default.
std::string empty_value_error(const CLI::App& app);

}  // namespace hysim::engine
