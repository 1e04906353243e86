// tools/cli/args: strict parsing of --name VALUE, --name=VALUE, --flag and positionals, and the
// messages that name the option and the value.
#include "tools/cli/args.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace plans::cli {
namespace {

using Args = std::vector<std::string>;

Options parse(const Args& args) { return Options(args, {"lat", "lon", "out"}, {"json", "force"}); }

// The UsageError's message, or "(no error)".
template <typename F>
std::string usage_error(F&& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(CliOptions, ValuesFlagsAndPositionalsInOrder) {
  const Options o = parse({"a.log", "--lat", "65.5", "--json", "-", "--out=dir/x", "b"});
  EXPECT_EQ(o.value("lat"), "65.5");
  EXPECT_EQ(o.value("out"), "dir/x");
  EXPECT_FALSE(o.value("lon"));
  EXPECT_TRUE(o.has("lat"));
  EXPECT_FALSE(o.has("lon"));
  EXPECT_TRUE(o.flag("json"));
  EXPECT_FALSE(o.flag("force"));
  EXPECT_EQ(o.positional(), (Args{"a.log", "-", "b"}));
}

TEST(CliOptions, AValueMayLookLikeAnOptionOrBeEmpty) {
  const Options o = parse({"--lat", "-5", "--lon", "--json", "--out="});
  EXPECT_EQ(o.value("lat"), "-5");
  EXPECT_EQ(o.value("lon"), "--json");  // taken as the value, so --json is not set
  EXPECT_FALSE(o.flag("json"));
  EXPECT_EQ(o.value("out"), "");
}

TEST(CliOptions, ANegativeNumberIsAPositionalButOtherDashWordsAreUnknownOptions) {
  EXPECT_EQ(parse({"-12.5"}).positional(), (Args{"-12.5"}));
  EXPECT_EQ(usage_error([] { parse({"-x"}); }), "unknown option '-x'");
  EXPECT_EQ(usage_error([] { parse({"--colour"}); }), "unknown option '--colour'");
  EXPECT_EQ(usage_error([] { parse({"--colour=red"}); }), "unknown option '--colour'");
  EXPECT_EQ(usage_error([] { parse({"--"}); }), "unknown option '--'");
}

TEST(CliOptions, MisusedOptionsNameTheOption) {
  EXPECT_EQ(usage_error([] { parse({"--lat"}); }), "option --lat needs a value");
  EXPECT_EQ(usage_error([] { parse({"--json=yes"}); }), "option --json takes no value");
  EXPECT_EQ(usage_error([] { parse({"--lat", "1", "--lat=2"}); }), "option --lat given twice");
  // A repeated flag is harmless.
  EXPECT_TRUE(parse({"--json", "--json"}).flag("json"));
}

TEST(CliOptions, NumbersAreCheckedAgainstTheirRange) {
  const Options o = parse({"--lat", "91", "--lon", "12x", "--out", "1e3"});
  EXPECT_EQ(usage_error([&] { o.number("lat", -90, 90); }), "--lat: 91 is outside [-90, 90]");
  EXPECT_EQ(usage_error([&] { o.number("lon", -180, 180); }), "--lon: '12x' is not a number");
  EXPECT_DOUBLE_EQ(o.number("out", 0, 1000), 1000.0);  // the bounds are inclusive
  EXPECT_EQ(usage_error([&] { o.number("out", 0, 999.5); }), "--out: 1e3 is outside [0, 999.5]");
  const Options none = parse({});
  EXPECT_EQ(usage_error([&] { none.number("lat", -90, 90); }), "--lat is required");
  EXPECT_FALSE(none.optional_number("lat", -90, 90));
  EXPECT_EQ(parse({"--lat", "-0.25"}).optional_number("lat", -90, 90), -0.25);
  EXPECT_EQ(usage_error([] { parse({"--lat", "nan"}).optional_number("lat", -90, 90); }),
            "--lat: 'nan' is not a number");
}

TEST(CliOptions, MaxPositionalNamesTheFirstExtraArgument) {
  const Options o = parse({"a", "b", "c"});
  EXPECT_EQ(usage_error([&] { o.max_positional(3); }), "(no error)");
  EXPECT_EQ(usage_error([&] { o.max_positional(1); }), "unexpected argument 'b'");
  EXPECT_EQ(usage_error([&] { o.max_positional(0); }), "unexpected argument 'a'");
  EXPECT_EQ(usage_error([] { parse({}).max_positional(0); }), "(no error)");
}

TEST(CliParseNumber, AcceptsPlainFiniteNumbers) {
  EXPECT_EQ(parse_number("12.5"), 12.5);
  EXPECT_EQ(parse_number("+12.5"), 12.5);
  EXPECT_EQ(parse_number("-7"), -7.0);
  EXPECT_EQ(parse_number("1e3"), 1000.0);
  EXPECT_EQ(parse_number(".5"), 0.5);
  const auto zero = parse_number("-0");
  ASSERT_TRUE(zero);
  EXPECT_TRUE(std::signbit(*zero));
}

TEST(CliParseNumber, RejectsAnythingElse) {
  for (const char* text : {"", "+", "-", "12abc", "1,5", " 1", "1 ", "nan", "NaN", "inf", "-inf",
                           "infinity", "1e999", "0x10", "++1", "+-1"}) {
    EXPECT_FALSE(parse_number(text)) << "'" << text << "'";
  }
}

}  // namespace
}  // namespace plans::cli
