// Coefficient-file readers (filter/geomag_files.cpp): the shipped files, and malformed input.
#include "filter/geomag.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

namespace plans::geomag {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string read_shipped(const std::string& file) {
  std::ifstream in(std::string(PLANS_SOURCE_DATA_DIR) + "/geomag/" + file);
  if (!in) throw std::runtime_error("cannot open " + file);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The first `count` lines of text.
std::string first_lines(const std::string& text, int count) {
  std::size_t at = 0;
  for (int i = 0; i < count && at != std::string::npos; ++i) at = text.find('\n', at + 1);
  return at == std::string::npos ? text : text.substr(0, at + 1);
}

std::string wmm_error(const std::string& text) {
  std::istringstream in(text);
  try {
    MagneticModel::from_wmm_cof(in, "test.cof");
  } catch (const ModelFileError& e) {
    return e.what();
  }
  return "no error";
}

std::string igrf_error(const std::string& text) {
  std::istringstream in(text);
  try {
    MagneticModel::from_igrf_table(in, "test.txt");
  } catch (const ModelFileError& e) {
    return e.what();
  }
  return "no error";
}

// --- WMM .COF ---

TEST(GeomagWmmFile, ShippedFilesParse) {
  std::ifstream in(std::string(PLANS_SOURCE_DATA_DIR) + "/geomag/WMM2025.COF");
  const MagneticModel m = MagneticModel::from_wmm_cof(in, "WMM2025.COF");
  EXPECT_EQ(m.name(), "WMM-2025");
  EXPECT_EQ(m.degree(), 12);
  EXPECT_EQ(m.valid_from_year(), 2025.0);
  EXPECT_EQ(m.valid_until_year(), 2030.0);
  const auto [c, sv] = m.coefficients_at(2025.0);
  EXPECT_EQ(c.g[GaussCoefficients::index(1, 0)], -29351.8);
  EXPECT_EQ(c.h[GaussCoefficients::index(1, 1)], 4545.4);
  EXPECT_EQ(sv.g[GaussCoefficients::index(1, 1)], 9.7);
  EXPECT_EQ(sv.h[GaussCoefficients::index(2, 1)], -27.7);
  EXPECT_EQ(c.g[GaussCoefficients::index(12, 12)], -0.7);
  EXPECT_EQ(sv.h[GaussCoefficients::index(12, 12)], -0.1);

  std::ifstream in2020(std::string(PLANS_SOURCE_DATA_DIR) + "/geomag/WMM2020.COF");
  const MagneticModel m2020 = MagneticModel::from_wmm_cof(in2020, "WMM2020.COF");
  EXPECT_EQ(m2020.name(), "WMM-2020");
  EXPECT_EQ(m2020.valid_from_year(), 2020.0);
  EXPECT_EQ(m2020.valid_until_year(), 2025.0);
}

const std::string small_cof =
    "    2025.0            WMM-2025     11/13/2024\n"
    "  1  0  -29351.8       0.0       12.0        0.0\n"
    "  1  1   -1410.8    4545.4        9.7      -21.5\n"
    "  2  0   -2556.6       0.0      -11.6        0.0\n"
    "  2  1    2951.1   -3133.6       -5.2      -27.7\n"
    "  2  2    1649.3    -815.1       -8.0      -12.1\n"
    "999999999999999999999999999999999999999999999999\n"
    "999999999999999999999999999999999999999999999999\n";

TEST(GeomagWmmFile, SmallFileCrLfAndBlankLinesAreAccepted) {
  std::string crlf;
  for (char ch : small_cof) crlf += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
  std::istringstream in("\n" + crlf + "anything after the terminator is ignored\n");
  const MagneticModel m = MagneticModel::from_wmm_cof(in, "small.cof");
  EXPECT_EQ(m.degree(), 2);
  EXPECT_EQ(m.coefficients_at(2025.0).value.h[GaussCoefficients::index(2, 2)], -815.1);
}

TEST(GeomagWmmFile, TruncatedFileIsRejected) {
  // The terminator line is required, so a cut anywhere is caught, even at the end of a degree.
  const std::string whole = read_shipped("WMM2025.COF");
  EXPECT_EQ(wmm_error(first_lines(whole, 40)),
            "test.cof:41: expected a coefficient line 'n m g h gdot hdot' or a line of 9s, "
            "found end of file");
  EXPECT_THAT(wmm_error(first_lines(small_cof, 6)), HasSubstr("test.cof:7: expected"));
  EXPECT_THAT(wmm_error(""),
              AllOf(StartsWith("test.cof:1: expected a header"), HasSubstr("end of file")));
  EXPECT_THAT(wmm_error(first_lines(whole, 40) + "999999999999\n"),
              StartsWith("test.cof:41: expected coefficient n = 8, m = 4 before the terminator"));
}

TEST(GeomagWmmFile, MalformedLinesNameLineAndExpectation) {
  auto with_line = [](int line, const std::string& replacement) {
    std::istringstream in(small_cof);
    std::string out, l;
    for (int i = 1; std::getline(in, l); ++i) out += (i == line ? replacement : l) + "\n";
    return out;
  };
  EXPECT_EQ(wmm_error(with_line(4, "  2  0   -2556.6       abc      -11.6        0.0")),
            "test.cof:4: expected h (a number), found 'abc'");
  EXPECT_EQ(wmm_error(with_line(4, "  2  0   -2556.6       inf      -11.6        0.0")),
            "test.cof:4: expected h (a number), found 'inf'");
  EXPECT_EQ(wmm_error(with_line(4, "  2  1    2951.1   -3133.6       -5.2      -27.7")),
            "test.cof:4: expected n = 2, m = 0 (coefficients in order n = 1.., m = 0..n), found "
            "'  2  1    2951.1   -3133.6       -5.2      -27.7'");
  EXPECT_THAT(wmm_error(with_line(3, "  1  2   -1410.8    4545.4        9.7      -21.5")),
              StartsWith("test.cof:3: expected n = 1, m = 1"));
  EXPECT_THAT(wmm_error(with_line(3, "  x  1   -1410.8    4545.4        9.7      -21.5")),
              StartsWith("test.cof:3: expected degree n (an integer), found 'x'"));
  EXPECT_THAT(wmm_error(with_line(3, "  1  1   -1410.8    4545.4        9.7")),
              StartsWith("test.cof:3: expected a coefficient line"));
  EXPECT_THAT(
      wmm_error(with_line(1, "WMM-2025 2025.0")),
      StartsWith("test.cof:1: expected the epoch (decimal year) (a number), found 'WMM-2025'"));
  EXPECT_THAT(wmm_error(with_line(1, "2025.0")), StartsWith("test.cof:1: expected a header line"));
  EXPECT_THAT(wmm_error(with_line(2, "999999999999")),
              HasSubstr("n = 1, m = 0 before the terminator"));
}

// --- IGRF table ---

TEST(GeomagIgrfFile, ShippedTableParses) {
  std::ifstream in(std::string(PLANS_SOURCE_DATA_DIR) + "/geomag/igrf14coeffs.txt");
  const MagneticModel m = MagneticModel::from_igrf_table(in, "igrf14coeffs.txt");
  EXPECT_EQ(m.name(), "IGRF-14");
  EXPECT_EQ(m.degree(), 13);
  EXPECT_EQ(m.valid_from_year(), 1900.0);
  EXPECT_EQ(m.valid_until_year(), 2030.0);
  const auto [c1900, r1900] = m.coefficients_at(1900.0);
  EXPECT_EQ(c1900.g[GaussCoefficients::index(1, 0)], -31543.0);
  EXPECT_EQ(c1900.h[GaussCoefficients::index(1, 1)], 5922.0);
  const auto [c2025, sv] = m.coefficients_at(2025.0);
  EXPECT_EQ(c2025.g[GaussCoefficients::index(1, 0)], -29350.0);
  EXPECT_EQ(sv.g[GaussCoefficients::index(1, 0)], 12.6);
  EXPECT_EQ(sv.h[GaussCoefficients::index(8, 8)], 0.2);
  EXPECT_EQ(c2025.g[GaussCoefficients::index(13, 13)], -0.4);
}

const std::string small_igrf =
    "# 14th Generation International Geomagnetic Reference Field, degree n=1,2\n"
    "c/s deg ord IGRF IGRF IGRF\n"
    "g/h n m 2015.0 2020.0 2025.0 2025-30\n"
    "g 1 0 -29441.46 -29403.41 -29350.0 12.6\n"
    "g 1 1  -1501.77  -1451.37  -1410.3 10.0\n"
    "h 1 1   4795.99   4653.35   4545.5 -21.5\n"
    "g 2 0  -2445.88  -2499.78  -2556.2 -11.2\n"
    "g 2 1   3012.20   2981.96   2950.9 -5.3\n"
    "h 2 1  -2845.41  -2991.72  -3133.6 -27.3\n"
    "g 2 2   1676.35   1676.86   1648.7 -8.3\n"
    "h 2 2   -642.17   -734.62   -814.2 -11.1\n";

TEST(GeomagIgrfFile, SmallTableAndNameFallbacks) {
  std::istringstream in(small_igrf);
  const MagneticModel m = MagneticModel::from_igrf_table(in, "whatever.txt");
  EXPECT_EQ(m.name(), "IGRF-14");
  EXPECT_EQ(m.degree(), 2);
  EXPECT_EQ(m.valid_from_year(), 2015.0);
  EXPECT_EQ(m.valid_until_year(), 2030.0);
  EXPECT_EQ(m.coefficients_at(2020.0).value.h[GaussCoefficients::index(2, 2)], -734.62);
  EXPECT_NEAR(m.coefficients_at(2026.0).rate.h[GaussCoefficients::index(2, 2)], -11.1, 1e-12);

  // Without the comment, the name comes from the source name, and without that it is "IGRF".
  const std::string no_comment = small_igrf.substr(small_igrf.find('\n') + 1);
  std::istringstream in13(no_comment), plain(no_comment);
  EXPECT_EQ(MagneticModel::from_igrf_table(in13, "igrf13coeffs.txt").name(), "IGRF-13");
  EXPECT_EQ(MagneticModel::from_igrf_table(plain, "coefficients.txt").name(), "IGRF");
}

TEST(GeomagIgrfFile, TruncatedTableIsRejected) {
  const std::string whole = read_shipped("igrf14coeffs.txt");
  // Mid-degree: line 100 is "g 9 8".
  EXPECT_THAT(igrf_error(first_lines(whole, 100)),
              AllOf(StartsWith("test.txt:101: expected h 9 8"), HasSubstr("end of file")));
  // At the end of degree 12: only the "degree n=1,13" of the header reveals it.
  const std::size_t end_of_12 = whole.find("\ng 13  0");
  ASSERT_NE(end_of_12, std::string::npos);
  EXPECT_THAT(igrf_error(whole.substr(0, end_of_12)),
              AllOf(HasSubstr("expected g 13 0"), HasSubstr("announces degree 13"),
                    HasSubstr("end of file")));
  EXPECT_THAT(igrf_error(first_lines(whole, 4)), StartsWith("test.txt:5: expected g 1 0"));
  EXPECT_THAT(igrf_error("# comment only\n"), StartsWith("test.txt:2: expected the header"));
}

TEST(GeomagIgrfFile, MalformedLinesNameLineAndExpectation) {
  auto with_line = [](int line, const std::string& replacement) {
    std::istringstream in(small_igrf);
    std::string out, l;
    for (int i = 1; std::getline(in, l); ++i) out += (i == line ? replacement : l) + "\n";
    return out;
  };
  EXPECT_EQ(igrf_error(with_line(5, "g 1 1  -1501.77  -1451.37  1.2.3 10.0")),
            "test.txt:5: expected a coefficient (a number), found '1.2.3'");
  EXPECT_EQ(igrf_error(with_line(5, "h 1 1   4795.99   4653.35   4545.5 -21.5")),
            "test.txt:5: expected g 1 1 (coefficients in order), found 'h 1 1   4795.99   "
            "4653.35   4545.5 -21.5'");
  EXPECT_THAT(igrf_error(with_line(7, "g 3 0  -2445.88  -2499.78  -2556.2 -11.2")),
              StartsWith("test.txt:7: expected g 2 0 (coefficients in order)"));
  EXPECT_THAT(igrf_error(with_line(7, "g 2 3  -2445.88  -2499.78  -2556.2 -11.2")),
              StartsWith("test.txt:7: expected g 2 0"));
  EXPECT_THAT(igrf_error(with_line(7, "g 2 0  -2445.88  -2499.78  -2556.2")),
              StartsWith("test.txt:7: expected 7 fields 'g/h n m' and 4 values"));
  EXPECT_THAT(igrf_error(with_line(3, "g/h n m 2015.0 2020.0 2025.0 2025")),
              StartsWith("test.txt:3: expected the secular-variation span 'YYYY-YY'"));
  EXPECT_THAT(igrf_error(with_line(3, "g/h n m 2015.0 2020.0 2025.0 2020-25")),
              StartsWith("test.txt:3: expected the secular-variation span 'YYYY-YY' (e.g. 2025-30) "
                         "starting at the last epoch"));
  EXPECT_THAT(igrf_error(with_line(3, "g/h n m 2015.0 2025.0 2020.0 2020-25")),
              StartsWith("test.txt:3: expected epochs in ascending order, found '2020.0'"));
  EXPECT_THAT(igrf_error(with_line(3, "n m g/h 2015.0 2020.0 2025.0 2025-30")),
              StartsWith("test.txt:3: expected the header 'g/h n m"));
}

}  // namespace
}  // namespace plans::geomag
