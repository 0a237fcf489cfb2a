#include "base/number.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hysim::base {
namespace {

TEST(ParseReal, ReadsTheDecimalForms) {
  EXPECT_EQ(parse_real("12").value, 12.0);
  EXPECT_EQ(parse_real("-3.5").value, -3.5);
  EXPECT_EQ(parse_real("+0.25").value, 0.25);
  EXPECT_EQ(parse_real(".5").value, 0.5);
  EXPECT_EQ(parse_real("5.").value, 5.0);
  EXPECT_EQ(parse_real("1e3").value, 1000.0);
  EXPECT_EQ(parse_real("2.5E-2").value, 0.025);
}

TEST(ParseReal, NamesEachProblem) {
  EXPECT_EQ(parse_real("").problem, NumberProblem::empty);
  EXPECT_EQ(parse_real("  ").problem, NumberProblem::empty);
  EXPECT_EQ(parse_real("abc").problem, NumberProblem::not_a_number);
  EXPECT_EQ(parse_real("0x10").problem, NumberProblem::not_a_number);
  EXPECT_EQ(parse_real("1e").problem, NumberProblem::not_a_number);
  EXPECT_EQ(parse_real("--1").problem, NumberProblem::not_a_number);
  EXPECT_EQ(parse_real(" 1").problem, NumberProblem::not_a_number);
  EXPECT_EQ(parse_real("1 ").problem, NumberProblem::not_a_number);
  EXPECT_EQ(parse_real("1,5").problem, NumberProblem::not_a_number);
  EXPECT_EQ(parse_real("inf").problem, NumberProblem::not_finite);
  EXPECT_EQ(parse_real("-Infinity").problem, NumberProblem::not_finite);
  EXPECT_EQ(parse_real("NaN").problem, NumberProblem::not_finite);
  EXPECT_EQ(parse_real("1e999").problem, NumberProblem::not_finite);
  EXPECT_TRUE(parse_real("1e-999"));  // underflows to zero: finite
  EXPECT_EQ(parse_real("5", 0, 4).problem, NumberProblem::out_of_range);
  EXPECT_TRUE(parse_real("4", 0, 4));
}

TEST(ParseUnsigned, DecimalEverywhereHexOnlyWhereAllowed) {
  EXPECT_EQ(parse_unsigned("42").value, 42u);
  EXPECT_EQ(parse_unsigned("18446744073709551615").value, UINT64_MAX);
  EXPECT_EQ(parse_unsigned("18446744073709551616").problem, NumberProblem::out_of_range);
  EXPECT_EQ(parse_unsigned("0x10").problem, NumberProblem::not_a_number);
  EXPECT_EQ(parse_unsigned("0x10", 0, UINT64_MAX, Hex::allowed).value, 16u);
  EXPECT_EQ(parse_unsigned("0x", 0, UINT64_MAX, Hex::allowed).problem, NumberProblem::not_a_number);
  EXPECT_EQ(parse_unsigned("1e3").problem, NumberProblem::not_an_integer);
  EXPECT_EQ(parse_unsigned("1.0").problem, NumberProblem::not_an_integer);
  EXPECT_EQ(parse_unsigned("-1").problem, NumberProblem::out_of_range);
  EXPECT_EQ(parse_unsigned("+1").problem, NumberProblem::not_a_number);
  EXPECT_EQ(parse_unsigned("").problem, NumberProblem::empty);
  EXPECT_EQ(parse_unsigned("9", 1, 8).problem, NumberProblem::out_of_range);
  EXPECT_EQ(parse_unsigned("0", 1, 8).problem, NumberProblem::out_of_range);
}

TEST(ParseSigned, ReadsSignsAndRefusesReals) {
  EXPECT_EQ(parse_signed("-7").value, -7);
  EXPECT_EQ(parse_signed("+7").value, 7);
  EXPECT_EQ(parse_signed("7.5").problem, NumberProblem::not_an_integer);
  EXPECT_EQ(parse_signed("3", 0, 2).problem, NumberProblem::out_of_range);
}

TEST(NumberMessage, OneWording) {
  EXPECT_EQ(number_message("--ticks", "1e3", NumberProblem::not_an_integer, "1 to 1099511627776"),
            "--ticks: '1e3' is not an integer (allowed: 1 to 1099511627776)");
  EXPECT_EQ(number_message("--seed", "", NumberProblem::empty, "0 to 18446744073709551615, or 0x hex"),
            "--seed: '' is empty (allowed: 0 to 18446744073709551615, or 0x hex)");
}

}  // namespace
}  // namespace hysim::base
