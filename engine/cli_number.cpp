#include "engine/cli_number.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <vector>

#include "base/number.hpp"

namespace hysim::engine {

namespace {

std::string shown(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

// A double CLI11 reads back exactly: hexadecimal floating point (strtold parses it without
// rounding, and a double's value is exact in long double).
std::string exact(double v) {
  char buf[64];
  const bool negative = std::signbit(v);
  const auto r = std::to_chars(buf, buf + sizeof buf, negative ? -v : v, std::chars_format::hex);
  return std::string(negative ? "-0x" : "0x") + std::string(buf, r.ptr);
}

std::string problem_text(const std::string& text, base::NumberProblem problem, const std::string& allowed) {
  // CLI11 puts "--flag: " before the text, which makes base::number_message's wording.
  const std::string full = base::number_message("", text, problem, allowed);
  return full.substr(2);
}

}  // namespace

std::string range_text(double lo, double hi, const std::string& unit) {
  return shown(lo) + " to " + shown(hi) + (unit.empty() ? "" : " " + unit);
}

CLI::Validator real_in(double lo, double hi, const std::string& unit) {
  const std::string allowed = range_text(lo, hi, unit);
  return CLI::Validator(
      [lo, hi, allowed](std::string& text) -> std::string {
        const auto r = base::parse_real(text, lo, hi);
        if (!r) return problem_text(text, r.problem, allowed);
        text = exact(r.value);
        return {};
      },
      "REAL in " + allowed);
}

CLI::Validator real_of(std::initializer_list<double> values, const std::string& unit) {
  std::string allowed;
  for (const double v : values) allowed += (allowed.empty() ? "" : ", ") + shown(v);
  if (!unit.empty()) allowed += " " + unit;
  std::vector<double> list(values);
  return CLI::Validator(
      [list, allowed](std::string& text) -> std::string {
        auto r = base::parse_real(text);
        if (r && std::find(list.begin(), list.end(), r.value) == list.end())
          r.problem = base::NumberProblem::out_of_range;
        if (!r) return problem_text(text, r.problem, allowed);
        text = exact(r.value);
        return {};
      },
      "one of " + allowed);
}

CLI::Validator integer_in(std::uint64_t lo, std::uint64_t hi) {
  const std::string allowed = "an integer " + std::to_string(lo) + " to " + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, allowed](std::string& text) -> std::string {
        const auto r = base::parse_unsigned(text, lo, hi);
        if (!r) return problem_text(text, r.problem, allowed);
        text = std::to_string(r.value);
        return {};
      },
      "INTEGER in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

std::string empty_value_error(const CLI::App& app) {
  if (!app.parsed()) return {};
  for (const CLI::Option* opt : app.get_options()) {
    if (opt->get_expected_min() == 0 || opt->count() == 0) continue;
    for (const std::string& value : opt->results()) {
      if (!value.empty()) continue;
      std::string description = opt->get_description();
      return base::number_message(opt->get_name(), value, base::NumberProblem::empty,
                                  description.empty() ? "a value" : description);
    }
  }
  for (const CLI::App* sub : app.get_subcommands())
    if (auto e = empty_value_error(*sub); !e.empty()) return e;
  return {};
}

}  // namespace hysim::engine
