#include "bridges/nmea/framer.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bridges/nmea/checksum.hpp"

namespace plans::nmea {
namespace {

using ::testing::HasSubstr;

const std::string kGga = "$GPGGA,193221.00,2037.72792,N,08704.08478,W,1,04,1.7,-30.40,M,-13.9,M,,*7D";
const std::string kGsa = "$GPGSA,A,3,10,28,09,13,,,,,,,,,03.4,01.7,03.0*00";
const std::string kGsv = "$GPGSV,3,1,12,28,14,150,41,09,15,254,41,10,43,192,47,13,06,081,36*7A";

std::vector<std::string> texts(const std::vector<FramedLine>& lines) {
  std::vector<std::string> out;
  for (const auto& l : lines) out.push_back(l.text);
  return out;
}

std::vector<FramedLine> feed_all(Framer& f, const std::string& bytes) {
  auto out = f.feed(bytes);
  for (auto& l : f.finish()) out.push_back(std::move(l));
  return out;
}

TEST(Framer, CompleteLinesComeOutParsed) {
  Framer f;
  const auto lines = f.feed(kGga + "\r\n" + kGsa + "\r\n" + kGsv + "\r\n");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].text, kGga);
  EXPECT_TRUE(lines[0].result.ok());
  EXPECT_TRUE(lines[1].result.ok());
  EXPECT_EQ(lines[2].result.status, Status::unsupported);
  EXPECT_EQ(f.counters(), (FramerCounters{.sentences = 2, .unsupported = 1}));
}

TEST(Framer, ChunksOfAnySizeGiveTheSameLines) {
  const std::string stream = "junk" + kGga + "\r\n" + kGsa + "\n" + kGsv + "\r" + kGga + "\r\n";
  Framer whole;
  const auto expected = texts(feed_all(whole, stream));
  ASSERT_EQ(expected.size(), 4u);
  for (std::size_t chunk = 1; chunk <= stream.size(); ++chunk) {
    Framer f;
    std::vector<FramedLine> got;
    for (std::size_t pos = 0; pos < stream.size(); pos += chunk) {
      for (auto& l : f.feed(stream.substr(pos, chunk))) got.push_back(std::move(l));
    }
    for (auto& l : f.finish()) got.push_back(std::move(l));
    EXPECT_EQ(texts(got), expected) << "chunk " << chunk;
    EXPECT_EQ(f.counters(), whole.counters()) << "chunk " << chunk;
  }
}

TEST(Framer, CrLfAndLoneTerminatorsAllEndALine) {
  Framer f;
  const auto lines = f.feed(kGsa + "\r" + kGsa + "\n" + kGsa + "\r\n\r\n\n" + kGsa + "\n");
  EXPECT_EQ(lines.size(), 4u);
  EXPECT_EQ(f.counters().garbage_bytes, 0u);  // blank lines are not garbage
}

TEST(Framer, BytesBetweenSentencesAreCountedAsGarbage) {
  Framer f;
  const std::string binary("\xB5\x62\x01\x07\x00\x5C", 6);  // a u-blox UBX header and more
  const auto lines = f.feed("hello " + binary + kGsa + "\r\n# comment\n" + kGsa + "\r\n");
  EXPECT_EQ(lines.size(), 2u);
  EXPECT_EQ(f.counters().garbage_bytes, 6u + 6u + 9u);
  EXPECT_EQ(f.counters().sentences, 2u);
}

TEST(Framer, ADollarInsideBinaryDataIsNotASentence) {
  Framer f;
  // 0x24 is '$': binary data that happens to hold it, followed by more binary.
  const std::string binary("\x10\x24\x41\x42\x00\x91\x03", 7);
  const auto lines = f.feed(binary + kGsa + "\r\n");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].text, kGsa);
  EXPECT_EQ(f.counters().garbage_bytes, 7u);  // "$AB" included, once the 0x00 showed it was binary
  EXPECT_EQ(f.counters().syntax_errors, 0u);
}

TEST(Framer, AnInterruptedSentenceIsASyntaxError) {
  Framer f;
  const auto lines = f.feed("$GPGSV,3,1,11,23,87,270,,13" + kGsa + "\r\n");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].text, "$GPGSV,3,1,11,23,87,270,,13");
  EXPECT_EQ(lines[0].result.status, Status::bad_syntax);
  EXPECT_THAT(lines[0].result.message, HasSubstr("interrupted by '$' after 27 characters"));
  EXPECT_TRUE(lines[1].result.ok());
  EXPECT_EQ(f.counters().syntax_errors, 1u);
  EXPECT_EQ(f.counters().sentences, 1u);
}

TEST(Framer, ASentenceWithItsChecksumButNoCrLfIsKept) {
  Framer f;
  const auto lines = f.feed(kGsa + kGga + "\r\n");  // gp-320fw cold boot does this
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_TRUE(lines[0].result.ok());
  EXPECT_EQ(lines[0].text, kGsa);
  EXPECT_TRUE(lines[1].result.ok());
}

TEST(Framer, BadChecksumsAreCounted) {
  Framer f;
  std::string bad = kGga;
  bad[10] = '9';
  const auto lines = f.feed(bad + "\r\n" + kGga + "\r\n");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].result.status, Status::bad_checksum);
  EXPECT_EQ(f.counters(), (FramerCounters{.sentences = 1, .bad_checksum = 1}));
}

TEST(Framer, OverlongLinesAreDroppedAndCounted) {
  const std::string body = "GPTXT,01,01,02," + std::string(300, 'x');
  const std::string longline = with_checksum(body);
  Framer f;
  const auto lines = f.feed(longline + "\r\n" + kGsa + "\r\n");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].text, kGsa);
  EXPECT_EQ(f.counters().overlong, 1u);
  EXPECT_EQ(f.counters().garbage_bytes, 0u);
  EXPECT_EQ(f.max_line_length(), 256u);
}

TEST(Framer, TheLengthLimitIsInclusiveAndConfigurable) {
  const std::string s82 = with_checksum("GPTXT,01,01,02," + std::string(80 - 19, 'y'));
  ASSERT_EQ(s82.size(), 80u);  // 80 characters + CR LF = NMEA's 82
  Framer nmea(80);
  EXPECT_EQ(nmea.feed(s82 + "\r\n").size(), 1u);
  EXPECT_EQ(nmea.counters().overlong, 0u);
  Framer strict(79);
  EXPECT_TRUE(strict.feed(s82 + "\r\n" + s82.substr(0, 79) + "\r\n").size() == 1u);
  EXPECT_EQ(strict.counters().overlong, 1u);
  // A '$' inside the too-long line starts over: the next sentence is not lost.
  Framer resync(50);
  const auto lines = resync.feed(std::string("$GPTXT,") + std::string(60, 'z') + kGsa + "\r\n");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].text, kGsa);
  EXPECT_EQ(resync.counters().overlong, 1u);
}

TEST(Framer, FinishParsesALastLineWithoutTerminator) {
  Framer f;
  EXPECT_TRUE(f.feed(kGsa).empty());
  const auto last = f.finish();
  ASSERT_EQ(last.size(), 1u);
  EXPECT_TRUE(last[0].result.ok());
  EXPECT_TRUE(f.finish().empty());
  EXPECT_EQ(f.feed(kGsa + "\n").size(), 1u);  // usable again
  EXPECT_EQ(f.counters().sentences, 2u);
}

TEST(Framer, TheGpsdCorpusFramesTheSameInOneChunkOrByteByByte) {
  const auto path = std::filesystem::path(PLANS_TEST_DATA_DIR) / "nmea" / "gpsd-3.22" /
                    "gp-320fw-2019-04-07-coldboot.log";  // the most damaged log
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string log = ss.str();
  ASSERT_GT(log.size(), 5000u);
  Framer whole;
  const auto expected = texts(feed_all(whole, log));
  Framer bytes;
  std::vector<FramedLine> got;
  for (char c : log) {
    for (auto& l : bytes.feed(std::string_view(&c, 1))) got.push_back(std::move(l));
  }
  for (auto& l : bytes.finish()) got.push_back(std::move(l));
  EXPECT_EQ(texts(got), expected);
  EXPECT_EQ(bytes.counters(), whole.counters());
  EXPECT_GT(whole.counters().bad_checksum, 20u);
  EXPECT_GT(whole.counters().sentences, 50u);
}

}  // namespace
}  // namespace plans::nmea
