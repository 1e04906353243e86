// parse(): the line-level rules (start, checksum, characters, address, dispatch). The fields of
// each sentence type are in test_decode.cpp.
#include "bridges/nmea/parser.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "bridges/nmea/checksum.hpp"

namespace plans::nmea {
namespace {

using ::testing::HasSubstr;

constexpr const char* kGga =
    "$GPGGA,193221.00,2037.72792,N,08704.08478,W,1,04,1.7,-30.40,M,-13.9,M,,*7D";

TEST(Parse, AValidSentence) {
  const auto r = parse(kGga);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_TRUE(r.checksum_present);
  EXPECT_EQ(r.address, "GPGGA");
  EXPECT_TRUE(r.message.empty());
  ASSERT_TRUE(r.sentence);
  EXPECT_EQ(r.sentence->talker, "GP");
  EXPECT_EQ(type_name(*r.sentence), "GGA");
}

TEST(Parse, LineEndingsAreIgnored) {
  for (const std::string end : {"\r\n", "\n", "\r", "\r\n\r\n"}) {
    const auto r = parse(kGga + end);
    EXPECT_TRUE(r.ok()) << r.message;
  }
}

TEST(Parse, ABadChecksumIsCountedNotDecoded) {
  const auto r = parse("$GPGGA,193221.00,2037.72792,N,08704.08478,W,1,04,1.7,-30.40,M,-13.9,M,,*7C");
  EXPECT_EQ(r.status, Status::bad_checksum);
  EXPECT_FALSE(r.sentence);
  EXPECT_TRUE(r.checksum_present);
  EXPECT_EQ(r.message, "checksum: the line says *7C, its characters give *7D");
  // One flipped character anywhere breaks it.
  std::string flipped = kGga;
  flipped[20] = '8';
  EXPECT_EQ(parse(flipped).status, Status::bad_checksum);
}

TEST(Parse, ChecksumHexMayBeLowerCase) {
  EXPECT_TRUE(parse("$GPRMC,193221.00,A,2037.7279,N,08704.0848,W,00.1,201.8,231207,01,W,A*2d").ok());
}

TEST(Parse, AMalformedChecksumIsASyntaxError) {
  for (const char* tail : {"*", "*7", "*7D0", "*XY", "*7D*43"}) {
    const std::string line = "$GPGSA,A,1,,,,,,,,,,,,,,," + std::string(tail);
    const auto r = parse(line);
    EXPECT_EQ(r.status, Status::bad_syntax) << line;
    EXPECT_THAT(r.message, HasSubstr("checksum: expected two hex digits after '*'")) << line;
  }
}

TEST(Parse, WithoutChecksumIsAcceptedAndSaysSo) {
  const auto r = parse("$GPGGA,193221.00,2037.72792,N,08704.08478,W,1,04,1.7,-30.40,M,-13.9,M,,");
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_FALSE(r.checksum_present);
}

TEST(Parse, UnknownTypesAreUnsupportedNotErrors) {
  for (const char* line : {"$GPGSV,3,1,12,28,14,150,41,09,15,254,41,10,43,192,47,13,06,081,36*7A",
                           "$GPTXT,01,01,02,ANTSTATUS=OK*3B", "$PGRME,15.0,M,22.5,M,27.0,M*1A",
                           "$GPGLL,4916.45,N,12311.12,W,225444,A", "!AIVDM,1,1,,B,177KQJ5000G?tO`K>RA1wUbN0TKH,0*5C",
                           "$PSRFTXTVersion GSW3.2.2_3.1.00.12-SDK003P1.01a *78"}) {
    const auto r = parse(line);
    EXPECT_EQ(r.status, Status::unsupported) << line << ": " << r.message;
    EXPECT_FALSE(r.sentence);
    EXPECT_FALSE(r.address.empty());
    EXPECT_THAT(r.message, HasSubstr("unsupported sentence " + r.address));
  }
  EXPECT_EQ(parse("$GPGSV,3,1,12*" + std::string("XX")).status, Status::bad_syntax);  // still checked
  const auto bad = parse("$GPGSV,3,1,12,28,14,150,41,09,15,254,41,10,43,192,47,13,06,081,36*7B");
  EXPECT_EQ(bad.status, Status::bad_checksum);  // checksum before type: a corrupted GSV is bad
}

TEST(Parse, AnyTwoLetterTalker) {
  for (const char* talker : {"GP", "GN", "GL", "GA", "GB", "BD", "QZ", "GI", "IN"}) {
    const std::string body = std::string(talker) + "ZDA,193223.00,23,12,2007,00,00";
    const auto r = parse(with_checksum(body));
    ASSERT_TRUE(r.ok()) << body << ": " << r.message;
    EXPECT_EQ(r.sentence->talker, talker);
  }
}

TEST(Parse, ProprietaryPlansSentencesHaveTalkerP) {
  const auto r = parse(with_checksum("PPLVH,120000.00,1.5,-2.25,100.0"));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.sentence->talker, "P");
  EXPECT_EQ(type_name(*r.sentence), "PLVH");
  EXPECT_EQ(r.address, "PPLVH");
}

TEST(Parse, NotASentence) {
  EXPECT_EQ(parse("").message, "empty line");
  EXPECT_EQ(parse("\r\n").message, "empty line");
  EXPECT_EQ(parse("GPGGA,1").message, "not a sentence: expected '$' or '!' at the start");
  EXPECT_EQ(parse("# comment").status, Status::bad_syntax);
  EXPECT_EQ(parse("$").status, Status::bad_syntax);
  EXPECT_THAT(parse("$gpgga,1").message, HasSubstr("address 'gpgga' is not upper-case"));
  EXPECT_THAT(parse("$,1,2").message, HasSubstr("address ''"));
  EXPECT_THAT(parse("$GPGSV for GNSS sats").message, HasSubstr("address 'GPGSV for GNSS s'"));
  EXPECT_THAT(parse("$SkyTraq,Venus6").message, HasSubstr("address 'SkyTraq'"));
}

TEST(Parse, ControlAndNonAsciiCharactersAreRejected) {
  std::string line = "$GPZDA,193223.00,23,12,2007,00,00";
  line[10] = '\x01';
  EXPECT_THAT(parse(line).message, HasSubstr("character 11 (0x01) is not allowed"));
  line[10] = '\xC3';
  EXPECT_THAT(parse(line).message, HasSubstr("(0xC3) is not allowed"));
  EXPECT_THAT(parse("$GPZDA,1932$23.00").message, HasSubstr("(0x24) is not allowed"));
  // A valid checksum does not make binary data a sentence.
  std::string body = "GPZDA,193223.00,2\x7F,12,2007,00,00";
  EXPECT_EQ(parse(with_checksum(body)).status, Status::bad_syntax);
}

TEST(Parse, FieldErrorsNameTheTypeAndField) {
  const auto r = parse(with_checksum("GPGGA,193221.00,49x7.1,N,08704.08478,W,1,04,1.7,-30.40,M,-13.9,M,,"));
  EXPECT_EQ(r.status, Status::bad_syntax);
  EXPECT_EQ(r.address, "GPGGA");
  EXPECT_EQ(r.message, "GGA field 2 (latitude): '49x7.1' is not ddmm.mmmm");
  const auto n = parse(with_checksum("GPGGA,193221.00,2037.72792,N,08704.08478,W,1,04,1.x,-30.40,M,-13.9,M,,"));
  EXPECT_EQ(n.message, "GGA field 8 (HDOP): '1.x' is not a number");
}

TEST(Parse, StatusNames) {
  EXPECT_EQ(name(Status::ok), "ok");
  EXPECT_EQ(name(Status::unsupported), "unsupported");
  EXPECT_EQ(name(Status::bad_checksum), "bad checksum");
  EXPECT_EQ(name(Status::bad_syntax), "bad syntax");
}

}  // namespace
}  // namespace plans::nmea
