#include "engine/json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace hysim::engine {
namespace {

TEST(Json, NestsAndSeparates) {
  JsonWriter w;
  w.begin_object().field("a", 1).key("b").begin_array().value(1.5).value("x").value(true).null().end_array();
  w.key("c").begin_object().end_object().field("d", std::uint64_t{18446744073709551615u}).end_object();
  EXPECT_EQ(w.str(), R"({"a":1,"b":[1.5,"x",true,null],"c":{},"d":18446744073709551615})");
}

TEST(Json, EscapesAndNonFinite) {
  JsonWriter w;
  w.begin_array().value("q\"\\\n\x01").value(std::numeric_limits<double>::quiet_NaN()).value(INFINITY).end_array();
  EXPECT_EQ(w.str(), R"(["q\"\\\n\u0001",null,null])");
}

TEST(Json, NumbersRoundTrip) {
  JsonWriter w;
  w.value(0.1);
  EXPECT_EQ(std::stod(w.str()), 0.1);
}

}  // namespace
}  // namespace hysim::engine
