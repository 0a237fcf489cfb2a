// Numbers as users write them, read one way everywhere (flags, case strings, device scripts,
// recordings' text fields): decimal, whole-string, finite; hexadecimal only where the caller says
// it is documented (seeds). The problem found is a value, and one function words it, so every
// reader reports a bad number alike: "NAME: 'TEXT' is not a number (allowed: RANGE)".
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace hysim::base {

//! What is wrong with a number's text; `none` when it was read.
enum class NumberProblem : std::uint8_t {
  none,
  empty,           //!< nothing, or only white space, was given
  not_a_number,    //!< not the decimal form (letters, two signs, a hex or exponent where none belongs, ...)
  not_an_integer,  //!< a real number where an integer belongs (1.5, 1e3)
  not_finite,      //!< inf, nan, or a value beyond the double range
  out_of_range,    //!< read, but outside the caller's range (or the type's)
};

//! The words for a problem, as they follow the quoted text: "is not a number".
std::string_view describe(NumberProblem problem);

//! The one wording of a bad number: "NAME: 'TEXT' <problem> (allowed: ALLOWED)".
std::string number_message(std::string_view name, std::string_view text, NumberProblem problem,
                           std::string_view allowed);

template <class T>
struct Parsed {
  T value{};
  NumberProblem problem = NumberProblem::none;
  explicit operator bool() const { return problem == NumberProblem::none; }
};

//! A finite decimal real: [+-]digits[.digits][(e|E)[+-]digits]; no hex, no inf or nan.
Parsed<double> parse_real(std::string_view text);
//! A real that must lie in [lo, hi].
Parsed<double> parse_real(std::string_view text, double lo, double hi);

//! Whether an unsigned integer may be written in hexadecimal (0x...) as well as in decimal.
enum class Hex : bool { no = false, allowed = true };

//! An unsigned integer in [lo, hi]: decimal digits only (or 0x hex where allowed); "1e3" and "1.0"
//! are not integers, "-1" is out of range.
Parsed<std::uint64_t> parse_unsigned(std::string_view text, std::uint64_t lo = 0, std::uint64_t hi = UINT64_MAX,
                                     Hex hex = Hex::no);

//! A signed integer in [lo, hi], decimal only.
Parsed<std::int64_t> parse_signed(std::string_view text, std::int64_t lo = INT64_MIN, std::int64_t hi = INT64_MAX);

}  // namespace hysim::base
