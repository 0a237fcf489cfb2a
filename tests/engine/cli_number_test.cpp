#include "engine/cli_number.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace hysim::engine {
namespace {

struct Parsed {
  bool ok = false;
  std::string error;
};

template <class T>
Parsed parse(CLI::Validator v, const std::string& text, T& target) {
  CLI::App app;
  app.add_option("--x", target)->transform(std::move(v));
  std::vector<std::string> args = {"--x", text};
  std::vector<const char*> argv = {"prog"};
  for (const auto& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    return {false, e.what()};
  }
  return {true, {}};
}

TEST(CliNumber, RealsArriveBitExact) {
  for (const char* text : {"0.1", "1e-3", "-360", "0.30000000000000004", "123.456789012345678"}) {
    double v = 0.0;
    ASSERT_TRUE(parse(real_in(-1e6, 1e6), text, v).ok) << text;
    EXPECT_EQ(v, std::strtod(text, nullptr)) << text;
  }
}

TEST(CliNumber, IntegersAreDecimalOnly) {
  std::uint64_t v = 0;
  ASSERT_TRUE(parse(integer_in(1, 1000), "010", v).ok);
  EXPECT_EQ(v, 10u);  // not octal 8
  EXPECT_EQ(parse(integer_in(1, 1000), "1e3", v).error, "--x: '1e3' is not an integer (allowed: an integer 1 to 1000)");
  EXPECT_EQ(parse(integer_in(1, 1000), "0x10", v).error, "--x: '0x10' is not a number (allowed: an integer 1 to 1000)");
  EXPECT_EQ(parse(integer_in(1, 1000), "1001", v).error, "--x: '1001' is out of range (allowed: an integer 1 to 1000)");
}

TEST(CliNumber, RealRangeAndMembership) {
  double v = 0.0;
  EXPECT_EQ(parse(real_in(0.25, 2, "ms"), "3", v).error, "--x: '3' is out of range (allowed: 0.25 to 2 ms)");
  EXPECT_EQ(parse(real_in(0.25, 2, "ms"), "nan", v).error, "--x: 'nan' is not a finite number (allowed: 0.25 to 2 ms)");
  float f = 0.0f;
  EXPECT_TRUE(parse(real_of({0.0, 12.0, 30.0}, "deg"), "12", f).ok);
  EXPECT_EQ(f, 12.0f);
  EXPECT_EQ(parse(real_of({0.0, 12.0, 30.0}, "deg"), "13", f).error,
            "--x: '13' is out of range (allowed: 0, 12, 30 deg)");
}

TEST(CliNumber, AnEmptyValueIsFoundOnAnyOption) {
  CLI::App app;
  std::string a, b;
  bool flag = false;
  app.add_option("--a", a, "Alpha, 1 to 2");
  app.add_option("--b", b, "Beta");
  app.add_flag("--f", flag, "a flag");
  const char* argv[] = {"prog", "--f", "--a", "1", "--b", ""};
  app.parse(6, argv);
  EXPECT_EQ(empty_value_error(app), "--b: '' is empty (allowed: Beta)");
}

}  // namespace
}  // namespace hysim::engine
