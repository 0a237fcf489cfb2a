#include "base/number.hpp"

#include <charconv>
#include <cmath>

namespace hysim::base {

namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }

bool is_blank(std::string_view text) {
  for (const char c : text)
    if (c != ' ' && c != '\t' && c != '\n' && c != '\r') return false;
  return true;
}

// The decimal real grammar, checked before from_chars (which would also take "inf", "nan" and
// hex digits in some forms). Sets `integral` when there is neither a fraction nor an exponent.
bool is_decimal_real(std::string_view t, bool& integral) {
  std::size_t i = 0;
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < t.size() && is_digit(t[i])) ++i, ++digits;
  integral = true;
  if (i < t.size() && t[i] == '.') {
    integral = false;
    ++i;
    while (i < t.size() && is_digit(t[i])) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    integral = false;
    ++i;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    std::size_t exp_digits = 0;
    while (i < t.size() && is_digit(t[i])) ++i, ++exp_digits;
    if (exp_digits == 0) return false;
  }
  return i == t.size();
}

}  // namespace

std::string_view describe(NumberProblem problem) {
  switch (problem) {
    case NumberProblem::none:
      return "is a number";
    case NumberProblem::empty:
      return "is empty";
    case NumberProblem::not_a_number:
      return "is not a number";
    case NumberProblem::not_an_integer:
      return "is not an integer";
    case NumberProblem::not_finite:
      return "is not a finite number";
    case NumberProblem::out_of_range:
      return "is out of range";
  }
  return "is not a number";
}

std::string number_message(std::string_view name, std::string_view text, NumberProblem problem,
                           std::string_view allowed) {
  std::string m(name);
  m += ": '";
  m += text;
  m += "' ";
  m += describe(problem);
  m += " (allowed: ";
  m += allowed;
  m += ")";
  return m;
}

Parsed<double> parse_real(std::string_view text) {
  if (text.empty() || is_blank(text)) return {0.0, NumberProblem::empty};
  bool integral = false;
  if (!is_decimal_real(text, integral)) {
    // Name inf and nan for what they are, whatever their case.
    std::string lower;
    for (char c : text) lower += static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    const std::string_view l =
        lower.front() == '+' || lower.front() == '-' ? std::string_view(lower).substr(1) : std::string_view(lower);
    if (l == "inf" || l == "infinity" || l == "nan") return {0.0, NumberProblem::not_finite};
    return {0.0, NumberProblem::not_a_number};
  }
  const char* begin = text.data() + (text.front() == '+' ? 1 : 0);
  const char* end = text.data() + text.size();
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec == std::errc::result_out_of_range) {
    // from_chars reports underflow the same way; a tiny magnitude is a finite zero-ish value.
    bool tiny = false;
    for (const char* p = begin; p < end; ++p)
      if (*p == 'e' || *p == 'E') tiny = p + 1 < end && p[1] == '-';
    if (!tiny) return {0.0, NumberProblem::not_finite};
    return {0.0, NumberProblem::none};
  }
  if (ec != std::errc() || ptr != end) return {0.0, NumberProblem::not_a_number};
  if (!std::isfinite(value)) return {0.0, NumberProblem::not_finite};
  return {value, NumberProblem::none};
}

Parsed<double> parse_real(std::string_view text, double lo, double hi) {
  auto r = parse_real(text);
  if (r && !(r.value >= lo && r.value <= hi)) r.problem = NumberProblem::out_of_range;
  return r;
}

Parsed<std::uint64_t> parse_unsigned(std::string_view text, std::uint64_t lo, std::uint64_t hi, Hex hex) {
  if (text.empty() || is_blank(text)) return {0, NumberProblem::empty};
  int radix = 10;
  std::string_view digits = text;
  if (hex == Hex::allowed && digits.size() > 2 && digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) {
    digits.remove_prefix(2);
    radix = 16;
  }
  bool all_digits = !digits.empty();
  for (const char c : digits) {
    const bool hex_digit = (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
    all_digits = all_digits && (is_digit(c) || (radix == 16 && hex_digit));
  }
  if (!all_digits) {
    bool integral = false;
    if (is_decimal_real(text, integral)) {
      if (!text.empty() && text.front() == '-') return {0, NumberProblem::out_of_range};
      if (!integral) return {0, NumberProblem::not_an_integer};
    }
    return {0, NumberProblem::not_a_number};
  }
  std::uint64_t value = 0;
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value, radix);
  if (ec == std::errc::result_out_of_range) return {0, NumberProblem::out_of_range};
  if (ec != std::errc() || ptr != digits.data() + digits.size()) return {0, NumberProblem::not_a_number};
  if (value < lo || value > hi) return {value, NumberProblem::out_of_range};
  return {value, NumberProblem::none};
}

Parsed<std::int64_t> parse_signed(std::string_view text, std::int64_t lo, std::int64_t hi) {
  if (text.empty() || is_blank(text)) return {0, NumberProblem::empty};
  bool integral = false;
  if (!is_decimal_real(text, integral)) return {0, NumberProblem::not_a_number};
  if (!integral) return {0, NumberProblem::not_an_integer};
  const char* begin = text.data() + (text.front() == '+' ? 1 : 0);
  std::int64_t value = 0;
  const auto [ptr, ec] = std::from_chars(begin, text.data() + text.size(), value);
  if (ec == std::errc::result_out_of_range) return {0, NumberProblem::out_of_range};
  if (ec != std::errc() || ptr != text.data() + text.size()) return {0, NumberProblem::not_a_number};
  if (value < lo || value > hi) return {value, NumberProblem::out_of_range};
  return {value, NumberProblem::none};
}

}  // namespace hysim::base
