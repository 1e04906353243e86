// parse() and the Framer on hostile input: random bytes, and every line of gpsd's logs mutated
// (bytes flipped, cut, duplicated, swapped). Nothing may crash or read out of bounds (the
// Sanitize build runs this under ASan+UBSan), and every result must be consistent: ok ⇔ a
// sentence, a message exactly when not ok, counters that add up to the lines framed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bridges/nmea/checksum.hpp"
#include "bridges/nmea/encoder.hpp"
#include "bridges/nmea/framer.hpp"
#include "bridges/nmea/parser.hpp"

namespace plans::nmea {
namespace {

void check_consistent(const ParseResult& r, const std::string& line) {
  ASSERT_EQ(r.ok(), r.sentence.has_value()) << line;
  ASSERT_EQ(r.ok(), r.message.empty()) << line << ": " << r.message;
  if (r.status == Status::unsupported) {
    ASSERT_FALSE(r.address.empty()) << line;
  }
  if (r.status == Status::bad_checksum) {
    ASSERT_TRUE(r.checksum_present) << line;
  }
  if (r.ok()) {
    // Whatever got through must be something the encoder can write again.
    EXPECT_NO_THROW((void)encode(*r.sentence)) << line;
  }
}

std::vector<std::string> corpus_lines() {
  std::vector<std::string> out;
  const auto dir = std::filesystem::path(PLANS_TEST_DATA_DIR) / "nmea" / "gpsd-3.22";
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".log") continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::string line;
    while (std::getline(in, line)) out.push_back(line);
  }
  return out;
}

TEST(Fuzz, RandomBytes) {
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> byte(0, 255), len(0, 120);
  int ok = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string line(static_cast<std::size_t>(len(rng)), '\0');
    for (auto& c : line) c = static_cast<char>(byte(rng));
    if (i % 2 == 0) line.insert(0, "$GP");  // get past the first check half of the time
    const auto r = parse(line);
    check_consistent(r, line);
    ok += r.ok();
  }
  EXPECT_EQ(ok, 0);  // random bytes are never a valid sentence
}

TEST(Fuzz, RandomPrintableFieldsWithValidChecksums) {
  // Past the checksum, into the field decoders: random fields from a small alphabet.
  std::mt19937 rng(2);
  const std::string alphabet = "0123456789.,-+NSEWAVMTKDPabc *";
  const char* const addresses[] = {"GPGGA", "GNRMC", "GPVTG", "GPGST", "GPGSA", "GPZDA", "PPLTF", "PPLVH"};
  std::uniform_int_distribution<std::size_t> pick(0, alphabet.size() - 1), len(0, 80), addr(0, 7);
  for (int i = 0; i < 40000; ++i) {
    std::string body = addresses[addr(rng)];
    const std::size_t n = len(rng);
    for (std::size_t k = 0; k < n; ++k) body += alphabet[pick(rng)];
    const std::string line = with_checksum(body);
    check_consistent(parse(line), line);
  }
}

TEST(Fuzz, MutatedCorpusLines) {
  const auto lines = corpus_lines();
  ASSERT_GT(lines.size(), 15000u);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> op(0, 5), byte(0, 255);
  int rejected = 0;
  for (const auto& original : lines) {
    for (int k = 0; k < 4; ++k) {
      std::string s = original;
      if (s.empty()) continue;
      std::uniform_int_distribution<std::size_t> at(0, s.size() - 1);
      switch (op(rng)) {
        case 0: s[at(rng)] = static_cast<char>(byte(rng)); break;     // flip a byte
        case 1: s.resize(at(rng)); break;                             // cut short
        case 2: s.insert(at(rng), s.substr(at(rng))); break;          // two merged
        case 3: s.erase(at(rng), 1); break;                           // a byte lost
        case 4: std::swap(s[at(rng)], s[at(rng)]); break;             // bytes swapped
        default: s.insert(at(rng), 1, ','); break;                    // a field too many
      }
      const auto r = parse(s);
      check_consistent(r, s);
      rejected += !r.ok();
    }
  }
  EXPECT_GT(rejected, 30000);  // the checksum and the field checks catch most damage
}

TEST(Fuzz, FramerOnRandomStreams) {
  std::mt19937 rng(4);
  std::uniform_int_distribution<int> byte(0, 255), chunk(1, 64), kind(0, 9);
  const auto lines = corpus_lines();
  std::uniform_int_distribution<std::size_t> which(0, lines.size() - 1);
  for (int round = 0; round < 50; ++round) {
    // Sentences, CR/LF, '$' and binary bytes interleaved.
    std::string stream;
    while (stream.size() < 20000) {
      const int k = kind(rng);
      if (k < 5) {
        stream += lines[which(rng)] + "\r\n";
      } else if (k < 8) {
        stream += static_cast<char>(byte(rng));
      } else if (k == 8) {
        stream += '$';
      } else {
        stream += std::string(static_cast<std::size_t>(chunk(rng)) * 10, 'x');
      }
    }
    Framer f(static_cast<std::size_t>(60 + round * 4));
    std::vector<FramedLine> out;
    for (std::size_t pos = 0; pos < stream.size();) {
      const auto n = std::min(stream.size() - pos, static_cast<std::size_t>(chunk(rng)));
      for (auto& l : f.feed(std::string_view(stream).substr(pos, n))) out.push_back(std::move(l));
      pos += n;
    }
    for (auto& l : f.finish()) out.push_back(std::move(l));
    const auto& c = f.counters();
    ASSERT_EQ(c.sentences + c.unsupported + c.bad_checksum + c.syntax_errors, out.size());
    for (const auto& l : out) {
      ASSERT_LE(l.text.size(), f.max_line_length());
      ASSERT_TRUE(l.text[0] == '$' || l.text[0] == '!');
      check_consistent(l.result, l.text);
    }
  }
}

}  // namespace
}  // namespace plans::nmea
