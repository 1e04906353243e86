#include "bridges/nmea/checksum.hpp"

#include <gtest/gtest.h>

namespace plans::nmea {
namespace {

TEST(Checksum, XorOfTheBodyAsRealReceiversSendIt) {
  // From gpsd's ac12.log and the NMEA standard's own example.
  EXPECT_EQ(checksum("GPGGA,193221.00,2037.72792,N,08704.08478,W,1,04,1.7,-30.40,M,-13.9,M,,"), 0x7D);
  EXPECT_EQ(checksum("GPGSA,A,3,10,28,09,13,,,,,,,,,03.4,01.7,03.0"), 0x00);
  EXPECT_EQ(checksum("GPRMC,193221.00,A,2037.7279,N,08704.0848,W,00.1,201.8,231207,01,W,A"), 0x2D);
  EXPECT_EQ(checksum(""), 0x00);
  EXPECT_EQ(checksum("A"), 0x41);
  EXPECT_EQ(checksum("AA"), 0x00);
}

TEST(Checksum, WithChecksumWritesUpperCaseHex) {
  EXPECT_EQ(with_checksum("GPGSA,A,3,10,28,09,13,,,,,,,,,03.4,01.7,03.0"),
            "$GPGSA,A,3,10,28,09,13,,,,,,,,,03.4,01.7,03.0*00");
  EXPECT_EQ(with_checksum("GPZDA,193223.00,23,12,2007,00,00"), "$GPZDA,193223.00,23,12,2007,00,00*69");
  EXPECT_EQ(with_checksum("PPLVH,120000.00,1.000,-2.000,100.00"),
            "$PPLVH,120000.00,1.000,-2.000,100.00*4E");
  EXPECT_EQ(with_checksum("AIVDM,1,1,,A,13u?etPv2;0n:dDPwUM1U1Cb069D,0", '!'),
            "!AIVDM,1,1,,A,13u?etPv2;0n:dDPwUM1U1Cb069D,0*24");
}

TEST(Checksum, ParseHexByteAcceptsBothCasesAndNothingElse) {
  EXPECT_EQ(parse_hex_byte("7D"), 0x7D);
  EXPECT_EQ(parse_hex_byte("7d"), 0x7D);
  EXPECT_EQ(parse_hex_byte("00"), 0x00);
  EXPECT_EQ(parse_hex_byte("FF"), 0xFF);
  EXPECT_EQ(parse_hex_byte("fF"), 0xFF);
  EXPECT_FALSE(parse_hex_byte(""));
  EXPECT_FALSE(parse_hex_byte("7"));
  EXPECT_FALSE(parse_hex_byte("7D0"));
  EXPECT_FALSE(parse_hex_byte("G0"));
  EXPECT_FALSE(parse_hex_byte(" 7"));
  EXPECT_FALSE(parse_hex_byte("-1"));
}

}  // namespace
}  // namespace plans::nmea
