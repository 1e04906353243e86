// Exact decimal text for the writer (daemon/config/decimal.cpp).
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <string>

#include "daemon/config/decimal.hpp"
#include "filter/geodesy.hpp"

namespace plans::config::detail {
namespace {

double read(const std::string& s) {
  double d = 0;
  std::from_chars(s.data(), s.data() + s.size(), d);
  return d;
}

TEST(Shortest, IsAlwaysATomlFloatThatReadsBack) {
  EXPECT_EQ(shortest(6000.0), "6000.0");
  EXPECT_EQ(shortest(0.1), "0.1");
  EXPECT_EQ(shortest(-2.5), "-2.5");
  EXPECT_EQ(shortest(1e20), "1e+20");
  EXPECT_EQ(shortest(123456789012345680000.0).find_first_of(".e") != std::string::npos, true);
  EXPECT_EQ(shortest(std::numeric_limits<double>::infinity()), "inf");
  for (const double v : {0.1 + 0.2, 1.0 / 3.0, 4.848e-6, 6378137.0, 5e-324}) {
    EXPECT_EQ(read(shortest(v)), v) << shortest(v);
  }
}

TEST(ExactDecimal, FindsTheShortDecimalOfADegreeValue) {
  const auto to_rad = [](double d) { return d * geodesy::deg; };
  // 0.2·deg / deg is not 0.2 in binary, but "0.2" is what converts back to 0.2·deg exactly.
  EXPECT_EQ(exact_decimal(0.2 * geodesy::deg, 0.2 * geodesy::deg / geodesy::deg, to_rad), "0.2");
  EXPECT_EQ(exact_decimal(75 * geodesy::deg, 75 * geodesy::deg / geodesy::deg, to_rad), "75.0");
  // A radian default with no short degree form: the long decimal still converts exactly.
  const double rad = 0.0175;
  const std::string s = exact_decimal(rad, rad / geodesy::deg, to_rad);
  EXPECT_EQ(to_rad(read(s)), rad) << s;
  // Squared conversions (a Markov 1σ to its variance) too.
  const double variance = 0.02 * 0.02;
  const auto to_var = [](double d) { return (d * geodesy::deg) * (d * geodesy::deg); };
  const std::string v = exact_decimal(variance, std::sqrt(variance) / geodesy::deg, to_var);
  EXPECT_EQ(to_var(read(v)), variance) << v;
}

TEST(ExactDecimal, FallsBackToTheGuess) {
  // No decimal maps to 1 through a conversion that always gives 0.
  EXPECT_EQ(exact_decimal(1.0, 2.5, [](double) { return 0.0; }), "2.5");
  EXPECT_EQ(
      exact_decimal(1.0, std::numeric_limits<double>::quiet_NaN(), [](double d) { return d; }),
      "nan");
}

TEST(TomlString, EscapesQuotesBackslashesAndControls) {
  EXPECT_EQ(toml_string("can0"), "\"can0\"");
  EXPECT_EQ(toml_string("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(toml_string("x\ny\tz"), "\"x\\ny\\tz\"");
  EXPECT_EQ(toml_string(std::string("\x01", 1)), "\"\\u0001\"");
  EXPECT_EQ(toml_string("Ålesund"), "\"Ålesund\"");  // UTF-8 passes through
}

}  // namespace
}  // namespace plans::config::detail
