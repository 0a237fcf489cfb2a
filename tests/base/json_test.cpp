// JSON as hysim writes it: keys in the order set, escapes, non-finite numbers as null, numbers
// that read back exactly, bad UTF-8 replaced, and device numbers rounded to significant digits.
#include "base/json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace hysim::base {
namespace {

TEST(Json, KeepsKeyOrderAndNests) {
  Json j;
  j["b"] = 1;
  j["a"] = Json::array({1.5, "x", true, nullptr});
  j["c"] = Json::object();
  j["d"] = std::uint64_t{18446744073709551615u};
  EXPECT_EQ(json_text(j), R"({"b":1,"a":[1.5,"x",true,null],"c":{},"d":18446744073709551615})");
}

TEST(Json, EscapesAndWritesNonFiniteAsNull) {
  const Json j = Json::array({"q\"\\\n\x01", std::numeric_limits<double>::quiet_NaN(), INFINITY});
  EXPECT_EQ(json_text(j), R"(["q\"\\\n\u0001",null,null])");
}

TEST(Json, NumbersReadBackExactly) {
  for (const double v : {0.1, 1.0 / 3.0, 29.99, 6.02214076e23, -1e-300}) {
    const std::string text = json_text(Json(v));
    EXPECT_EQ(std::stod(text), v) << text;
  }
}

TEST(Json, ReplacesBytesThatAreNotUtf8) {
  // A case file name read from disk may be any bytes; the document is still written.
  EXPECT_EQ(json_text(Json("a\xff"
                           "b")),
            "\"a\xEF\xBF\xBD"
            "b\"");
}

TEST(Json, RoundedNumbersKeepTheirSignificantDigits) {
  EXPECT_EQ(json_text(rounded_number(2.0 / 7.0, 9)), "0.285714286");
  EXPECT_EQ(json_text(rounded_number(-0.6 / 7.0, 9)), "-0.0857142857");
  EXPECT_EQ(json_text(rounded_number(300.0000000001, 9)), "300");  // an integer reads as one
  EXPECT_EQ(json_text(rounded_number(-0.0, 9)), "0");
  EXPECT_EQ(json_text(rounded_number(1e-5, 9)), "1e-05");
  EXPECT_TRUE(rounded_number(std::numeric_limits<double>::quiet_NaN(), 9).is_null());
  EXPECT_TRUE(rounded_number(-INFINITY, 9).is_null());
}

}  // namespace
}  // namespace hysim::base
