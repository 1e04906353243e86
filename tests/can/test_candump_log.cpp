#include "bridges/can/candump_log.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace plans::can {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

LogRecord parsed(std::string_view line) {
  const LogParseResult r = parse_candump_line(line);
  EXPECT_TRUE(r.ok()) << line << ": " << (r.ok() ? "" : r.error());
  return r.ok() ? r.record() : LogRecord{};
}

std::string error_of(std::string_view line) {
  const LogParseResult r = parse_candump_line(line);
  EXPECT_FALSE(r.ok()) << line;
  return r.ok() ? "" : r.error();
}

TEST(CandumpLog, ParsesTheContractExample) {
  const LogRecord r = parsed("(1733000000.250000) can0 300#0102030405060708");
  EXPECT_EQ(r.time.time_since_epoch().count(), 1733000000250000LL);  // integer microseconds: exact
  EXPECT_EQ(r.interface, "can0");
  EXPECT_EQ(r.frame.id, 0x300U);
  EXPECT_FALSE(r.frame.extended);
  EXPECT_FALSE(r.frame.rtr);
  EXPECT_EQ(r.frame.len, 8);
  EXPECT_EQ(r.frame.data, (std::array<std::uint8_t, 8>{1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(r.direction, Direction::unspecified);
  // The time converts to a UTC calendar time through std::chrono.
  const auto day = std::chrono::floor<std::chrono::days>(r.time);
  EXPECT_EQ(day, std::chrono::sys_days(std::chrono::year(2024) / std::chrono::November / 30));
  EXPECT_EQ(r.time - day, std::chrono::hours(20) + std::chrono::minutes(53) + std::chrono::seconds(20) +
                              std::chrono::milliseconds(250));
}

// Lines exactly as candump -l (and candump -l -x, asc2log) writes them: formatting the parse gives the
// same bytes back.
TEST(CandumpLog, RoundTripsCandumpOutputByteForByte) {
  const std::vector<std::string> lines = {
      "(1733000000.250000) can0 300#0102030405060708",
      "(1733000000.000001) can0 305#",
      "(1733000000.999999) vcan0 7FF#00",
      "(0000000001.000000) can1 000#FFEEDDCCBBAA9988",
      "(1733000000.250000) can0 12345678#DEADBEEF",
      "(1733000000.250000) can0 00000001#",
      "(1733000000.250000) can0 1FFFFFFF#0011223344556677",
      "(1733000000.250000) can0 301#R",
      "(1733000000.250000) can0 301#R8",
      "(1733000000.250000) can0 12345678#R3",
      "(1733000000.250000) can0 300#0102 R",
      "(1733000000.250000) can0 300#0102 T",
      "(12345678901.000000) can0 300#01",  // beyond 2286: 11 digits
      "(1733000000.250000) abcdefghijklmno 123#45",
  };
  for (const std::string& line : lines) {
    EXPECT_EQ(format_candump_line(parsed(line)), line);
  }
}

TEST(CandumpLog, FlagsExtendedRtrAndDirection) {
  LogRecord r = parsed("(1733000000.250000) can0 12345678#AABB");
  EXPECT_TRUE(r.frame.extended);
  EXPECT_EQ(r.frame.id, 0x12345678U);
  EXPECT_EQ(r.frame.len, 2);
  r = parsed("(1733000000.250000) can0 00000300#");
  EXPECT_TRUE(r.frame.extended);  // 8 digits = extended, even for a small value
  EXPECT_EQ(r.frame.id, 0x300U);
  r = parsed("(1733000000.250000) can0 300#R");
  EXPECT_TRUE(r.frame.rtr);
  EXPECT_EQ(r.frame.len, 0);
  r = parsed("(1733000000.250000) can0 300#R5");
  EXPECT_TRUE(r.frame.rtr);
  EXPECT_EQ(r.frame.len, 5);
  EXPECT_EQ(r.frame.data, (std::array<std::uint8_t, 8>{}));
  EXPECT_EQ(parsed("(1733000000.250000) can0 300#01 R").direction, Direction::rx);
  EXPECT_EQ(parsed("(1733000000.250000) can0 300#01 T").direction, Direction::tx);
}

TEST(CandumpLog, EmptyDataIsAZeroLengthFrame) {
  const LogRecord r = parsed("(1733000000.250000) can0 300#");
  EXPECT_EQ(r.frame.len, 0);
  EXPECT_FALSE(r.frame.rtr);
}

TEST(CandumpLog, AcceptsLowerCaseSeparatorsPaddingAndLineEnds) {
  const LogRecord lower = parsed("(1733000000.250000) can0 3ab#deadbeef");
  EXPECT_EQ(lower.frame.id, 0x3ABU);
  EXPECT_EQ(lower.frame.data[0], 0xDE);
  EXPECT_EQ(lower.frame.data[3], 0xEF);
  EXPECT_EQ(format_candump_line(lower), "(1733000000.250000) can0 3AB#DEADBEEF");
  // candump right-aligns interface names when it logs several: "(…)  can0 …" next to "(…) vcan10 …".
  EXPECT_EQ(parsed("(1733000000.250000)   can0 300#01").interface, "can0");
  EXPECT_EQ(parsed("(1733000000.250000) can0 300#11.22.33").frame.len, 3);
  EXPECT_EQ(parsed("(1733000000.250000) can0 300#11.22.33").frame.data[2], 0x33);
  EXPECT_EQ(parsed("(1733000000.250000) can0 300#0102\n").frame.len, 2);
  EXPECT_EQ(parsed("(1733000000.250000) can0 300#0102\r\n").frame.len, 2);
  EXPECT_EQ(parsed("(1733000000.250000)\tcan0\t300#0102 \t").frame.len, 2);
  // Fewer seconds digits than candump's 10 (old can-utils, hand-written logs).
  EXPECT_EQ(parsed("(5.000100) can0 300#").time.time_since_epoch().count(), 5000100);
}

TEST(CandumpLog, RejectsMalformedLinesNamingThePart) {
  const std::string ok_tail = " can0 300#01";
  EXPECT_THAT(error_of(""), HasSubstr("empty line"));
  EXPECT_THAT(error_of("1733000000.250000 can0 300#01"), HasSubstr("expected '('"));
  EXPECT_THAT(error_of("(.250000)" + ok_tail), HasSubstr("expected seconds"));
  EXPECT_THAT(error_of("(-1.250000)" + ok_tail), HasSubstr("expected seconds"));
  EXPECT_THAT(error_of("(1733000000)" + ok_tail), HasSubstr("expected '.'"));
  EXPECT_THAT(error_of("(1733000000.25)" + ok_tail), HasSubstr("exactly 6 digits"));
  EXPECT_THAT(error_of("(1733000000.2500000)" + ok_tail), HasSubstr("exactly 6 digits"));
  EXPECT_THAT(error_of("(1733000000.250000" + ok_tail), HasSubstr("expected ')'"));
  EXPECT_THAT(error_of("(99999999999999999999.000000)" + ok_tail), HasSubstr("seconds out of range"));
  EXPECT_THAT(error_of("(1733000000.250000)can0 300#01"), HasSubstr("space after the timestamp"));
  EXPECT_THAT(error_of("(1733000000.250000) "), HasSubstr("interface: missing"));
  EXPECT_THAT(error_of("(1733000000.250000) can0"), HasSubstr("frame: missing"));
  EXPECT_THAT(error_of("(1733000000.250000) abcdefghijklmnop 300#01"), HasSubstr("longer than 15"));
  EXPECT_THAT(error_of("(1733000000.250000) can0 30001"), HasSubstr("no '#'"));
  EXPECT_THAT(error_of("(1733000000.250000) can0 30#01"), HasSubstr("3 hex digits (11-bit) or 8"));
  EXPECT_THAT(error_of("(1733000000.250000) can0 0300#01"), HasSubstr("3 hex digits (11-bit) or 8"));
  EXPECT_THAT(error_of("(1733000000.250000) can0 30G#01"), HasSubstr("not hexadecimal"));
  EXPECT_THAT(error_of("(1733000000.250000) can0 800#01"), HasSubstr("exceeds 11 bits"));
  EXPECT_THAT(error_of("(1733000000.250000) can0 20000080#0000000000000000"), HasSubstr("error-frame flag"));
  EXPECT_THAT(error_of("(1733000000.250000) can0 40000000#"), HasSubstr("exceeds 29 bits"));
  EXPECT_THAT(error_of("(1733000000.250000) can0 300##10102"), HasSubstr("CAN FD"));
  EXPECT_THAT(error_of("(1733000000.250000) can0 300#R9"), HasSubstr("DLC digit 0-8"));
  EXPECT_THAT(error_of("(1733000000.250000) can0 300#R12"), HasSubstr("DLC digit 0-8"));
  EXPECT_THAT(error_of("(1733000000.250000) can0 300#010"), HasSubstr("pairs of hex digits"));
  EXPECT_THAT(error_of("(1733000000.250000) can0 300#0x01"), HasSubstr("pairs of hex digits"));
  EXPECT_THAT(error_of("(1733000000.250000) can0 300#010203040506070809"), HasSubstr("more than 8 bytes"));
  EXPECT_THAT(error_of("(1733000000.250000) can0 300#0102030405060708_9"), HasSubstr("DLC suffix"));
  EXPECT_THAT(error_of("(1733000000.250000) can0 300#01."), HasSubstr("ends with '.'"));
  EXPECT_THAT(error_of("(1733000000.250000) can0 300#.01"), HasSubstr("pairs of hex digits"));
  EXPECT_THAT(error_of("(1733000000.250000) can0 300#01 X"), HasSubstr("'X' after the frame"));
  EXPECT_THAT(error_of("(1733000000.250000) can0 300#01 R extra"), HasSubstr("'extra' after the frame"));
}

TEST(CandumpLog, FormatRefusesRecordsNoLogCanHold) {
  LogRecord r = parsed("(1733000000.250000) can0 300#01");
  LogRecord bad = r;
  bad.time = LogTime(std::chrono::microseconds(-1));
  EXPECT_THROW(format_candump_line(bad), std::invalid_argument);
  bad = r;
  bad.interface = "";
  EXPECT_THROW(format_candump_line(bad), std::invalid_argument);
  bad.interface = "can 0";
  EXPECT_THROW(format_candump_line(bad), std::invalid_argument);
  bad.interface = "abcdefghijklmnop";
  EXPECT_THROW(format_candump_line(bad), std::invalid_argument);
  bad = r;
  bad.frame.id = 0x800;
  EXPECT_THROW(format_candump_line(bad), std::invalid_argument);
  bad.frame.extended = true;
  EXPECT_NO_THROW(format_candump_line(bad));
  bad.frame.id = 0x20000000;
  EXPECT_THROW(format_candump_line(bad), std::invalid_argument);
  bad = r;
  bad.frame.len = 9;
  EXPECT_THROW(format_candump_line(bad), std::invalid_argument);
  // Time zero and a time with zero microseconds are padded.
  r.time = LogTime{};
  EXPECT_EQ(format_candump_line(r), "(0000000000.000000) can0 300#01");
}

TEST(CandumpReader, SkipsCommentsAndNumbersLines) {
  std::istringstream in(
      "# recorded by plans-sim\n"
      "(1733000000.250000) can0 300#0102030405060708\n"
      "\n"
      "DROPCOUNT: dropped 3 CAN frames on 'can0' socket (total drops 3)\n"
      "(1733000000.260000) can0 301#zz\n"
      "(1733000000.270000) can0 302#0102\r\n"
      "(1733000000.280000) can0 303#01");  // no newline at the end
  CandumpReader reader(in);
  auto line = reader.next();
  ASSERT_TRUE(line);
  EXPECT_EQ(line->number, 2U);
  ASSERT_TRUE(line->result.ok());
  EXPECT_EQ(line->result.record().frame.id, 0x300U);
  line = reader.next();
  ASSERT_TRUE(line);
  EXPECT_EQ(line->number, 5U);
  ASSERT_FALSE(line->result.ok());
  EXPECT_THAT(line->result.error(), StartsWith("line 5: frame:"));
  line = reader.next();
  ASSERT_TRUE(line);
  EXPECT_EQ(line->number, 6U);
  ASSERT_TRUE(line->result.ok());
  EXPECT_EQ(line->result.record().frame.len, 2);
  line = reader.next();
  ASSERT_TRUE(line);
  EXPECT_EQ(line->number, 7U);
  ASSERT_TRUE(line->result.ok());
  EXPECT_EQ(line->result.record().time.time_since_epoch().count(), 1733000000280000LL);
  EXPECT_FALSE(reader.next());
  EXPECT_EQ(reader.skipped_lines(), 3U);
}

// Interoperability with can-utils itself (a dependency installed by scripts/setup): log2asc reads
// what format_candump_line() writes, and asc2log's output (formatted by can-utils' own lib.c) is
// parsed back and matches byte for byte what format_candump_line() makes of the same record.
TEST(CandumpLog, InteroperatesWithCanUtilsLog2ascAndAsc2log) {
  namespace fs = std::filesystem;
  const fs::path log2asc = "/usr/bin/log2asc";
  const fs::path asc2log = "/usr/bin/asc2log";
  ASSERT_TRUE(fs::exists(log2asc) && fs::exists(asc2log)) << "can-utils missing: run scripts/setup";

  std::string dir_template = (fs::temp_directory_path() / "plans-candump-XXXXXX").string();
  ASSERT_NE(mkdtemp(dir_template.data()), nullptr);
  const fs::path dir = dir_template;
  struct RemoveOnExit {
    fs::path path;
    ~RemoveOnExit() {
      std::error_code ignored;
      fs::remove_all(path, ignored);
    }
  } const cleanup{dir};

  std::vector<LogRecord> records;
  const std::vector<std::string> frames = {"300#0102030405060708", "12345678#AABB", "301#R",  "302#",
                                           "303#R5",               "7FF#00FF10",    "1ABCDEF0#11"};
  for (std::size_t i = 0; i < frames.size(); ++i) {
    records.push_back(parsed("(1733000000." + std::to_string(250000 + 12345 * i) + ") can0 " + frames[i]));
  }
  {
    std::ofstream out(dir / "in.log");
    for (const LogRecord& r : records) out << format_candump_line(r) << '\n';
  }
  const std::string in_log = (dir / "in.log").string();
  const std::string asc = (dir / "out.asc").string();
  const std::string back_log = (dir / "back.log").string();
  const std::string cmd = log2asc.string() + " -I " + in_log + " -O " + asc + " can0 && " + asc2log.string() +
                          " -I " + asc + " -O " + back_log + " 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;

  std::vector<std::pair<std::string, LogRecord>> back;  // asc2log's line and our parse of it
  std::ifstream back_file(dir / "back.log");
  std::string text;
  while (std::getline(back_file, text)) {
    if (text.empty() || text.front() != '(') continue;
    const LogParseResult r = parse_candump_line(text);
    ASSERT_TRUE(r.ok()) << text << ": " << r.error();
    back.emplace_back(text, r.record());
  }
  ASSERT_EQ(back.size(), records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    const LogRecord& got = back[i].second;
    EXPECT_EQ(got.interface, "can0");
    EXPECT_EQ(got.direction, Direction::rx);  // asc2log marks every frame "R" (received)
    EXPECT_EQ(got.frame.id, records[i].frame.id) << i;
    EXPECT_EQ(got.frame.len, records[i].frame.len) << i;
    EXPECT_EQ(got.frame.data, records[i].frame.data) << i;
    EXPECT_EQ(got.frame.extended, records[i].frame.extended) << i;
    EXPECT_EQ(got.frame.rtr, records[i].frame.rtr) << i;
    // asc2log re-bases the absolute time (it reads the ASC date line) but keeps the spacing exactly.
    if (i > 0) {
      EXPECT_EQ(got.time - back[i - 1].second.time, records[i].time - records[i - 1].time) << i;
    }
    // can-utils' own formatting of the record equals ours.
    EXPECT_EQ(format_candump_line(got), back[i].first);
  }
}

}  // namespace
}  // namespace plans::can
