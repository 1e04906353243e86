// Readers for the two coefficient-file layouts: NOAA WMM .COF and the IAGA IGRF table.
#include "filter/geomag.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <istream>
#include <string>
#include <vector>

namespace plans::geomag {
namespace {

// 'text', in quotes. Built by appending: GCC 12 at -O3 warns falsely (-Wrestrict, its bug 105329)
// about "'" + std::string.
std::string quoted(std::string_view text) {
  std::string out;
  out.reserve(text.size() + 2);
  out.append(1, '\'').append(text).append(1, '\'');
  return out;
}

// Reads a stream line by line, remembering the line number for error messages.
class LineReader {
 public:
  LineReader(std::istream& in, std::string_view source) : in_(in), source_(source) {}

  // The next line (a trailing '\r' removed); false at the end of the stream.
  bool next() {
    if (!std::getline(in_, line_)) return false;
    ++number_;
    if (!line_.empty() && line_.back() == '\r') line_.pop_back();
    split();
    return true;
  }
  // The next line with at least one token.
  bool next_nonblank() {
    while (next())
      if (!tokens_.empty()) return true;
    return false;
  }

  const std::string& line() const { return line_; }
  const std::vector<std::string_view>& tokens() const { return tokens_; }

  [[noreturn]] void fail(std::string_view expected, std::string_view found) const {
    throw ModelFileError(std::string(source_) + ":" + std::to_string(number_) + ": expected " +
                         std::string(expected) + ", found " + std::string(found));
  }
  [[noreturn]] void fail_here(std::string_view expected) const {
    fail(expected, quoted(line_));
  }
  [[noreturn]] void fail_at_end(std::string_view expected) {
    ++number_;  // the line that is missing
    fail(expected, "end of file");
  }

  double number(std::string_view token, std::string_view what) const {
    double v = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (ec != std::errc() || end != token.data() + token.size() || !std::isfinite(v))
      fail(std::string(what) + " (a number)", quoted(token));
    return v;
  }
  int integer(std::string_view token, std::string_view what) const {
    int v = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (ec != std::errc() || end != token.data() + token.size())
      fail(std::string(what) + " (an integer)", quoted(token));
    return v;
  }

 private:
  void split() {
    tokens_.clear();
    const std::string_view s(line_);
    std::size_t i = 0;
    while (true) {
      while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      if (i == s.size()) break;
      const std::size_t start = i;
      while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      tokens_.push_back(s.substr(start, i - start));
    }
  }

  std::istream& in_;
  std::string_view source_;
  std::string line_;
  std::vector<std::string_view> tokens_;
  int number_ = 0;
};

std::string order_text(char kind, int n, int m) {
  return std::string(1, kind) + " " + std::to_string(n) + " " + std::to_string(m);
}

GaussCoefficients sized(int degree) {
  const std::size_t size = GaussCoefficients::index(degree, degree) + 1;
  return {degree, std::vector<double>(size, 0.0), std::vector<double>(size, 0.0)};
}

void grow(GaussCoefficients& c, int degree) {
  c.degree = degree;
  c.g.resize(GaussCoefficients::index(degree, degree) + 1, 0.0);
  c.h.resize(c.g.size(), 0.0);
}

// "14th Generation International ..." gives "IGRF-14"; failing that, digits after "igrf" in the
// source name ("igrf14coeffs.txt"); failing that, "IGRF".
std::string igrf_name(std::string_view first_comment, std::string_view source_name) {
  std::size_t i = first_comment.find_first_not_of("# \t");
  if (i != std::string_view::npos) {
    const std::size_t digits_end = first_comment.find_first_not_of("0123456789", i);
    if (digits_end != i && digits_end != std::string_view::npos &&
        first_comment.find("Generation International Geomagnetic Reference Field", digits_end) !=
            std::string_view::npos)
      return "IGRF-" + std::string(first_comment.substr(i, digits_end - i));
  }
  std::string lower(source_name);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (const std::size_t at = lower.find("igrf"); at != std::string::npos) {
    const std::size_t start = at + 4;
    const std::size_t end = std::min(lower.find_first_not_of("0123456789", start), lower.size());
    if (end > start) return "IGRF-" + lower.substr(start, end - start);
  }
  return "IGRF";
}

// The maximum degree announced by a comment "... degree n=1,13 ...", or 0 if none.
int announced_degree(std::string_view comment) {
  constexpr std::string_view key = "degree n=1,";
  const std::size_t at = comment.find(key);
  if (at == std::string_view::npos) return 0;
  int v = 0;
  const char* first = comment.data() + at + key.size();
  std::from_chars(first, comment.data() + comment.size(), v);
  return v;
}

}  // namespace

MagneticModel MagneticModel::from_wmm_cof(std::istream& in, std::string_view source_name) {
  LineReader rd(in, source_name);
  constexpr std::string_view header = "a header line 'epoch model-name release-date'";
  if (!rd.next_nonblank()) rd.fail_at_end(header);
  if (rd.tokens().size() < 2) rd.fail_here(header);
  const double epoch = rd.number(rd.tokens()[0], "the epoch (decimal year)");
  std::string name(rd.tokens()[1]);

  GaussCoefficients main = sized(0), sv = sized(0);
  int n_next = 1, m_next = 0;
  constexpr std::string_view row = "a coefficient line 'n m g h gdot hdot' or a line of 9s";
  while (true) {
    if (!rd.next_nonblank()) rd.fail_at_end(row);
    const auto& t = rd.tokens();
    if (t[0].size() >= 6 && t[0].find_first_not_of('9') == std::string_view::npos) break;
    if (t.size() != 6) rd.fail_here(row);
    const int n = rd.integer(t[0], "degree n"), m = rd.integer(t[1], "order m");
    if (n != n_next || m != m_next)
      rd.fail("n = " + std::to_string(n_next) + ", m = " + std::to_string(m_next) +
                  " (coefficients in order n = 1.., m = 0..n)",
              quoted(rd.line()));
    main.g.push_back(rd.number(t[2], "g"));
    main.h.push_back(rd.number(t[3], "h"));
    sv.g.push_back(rd.number(t[4], "gdot"));
    sv.h.push_back(rd.number(t[5], "hdot"));
    if (m == n)
      ++n_next, m_next = 0;
    else
      ++m_next;
  }
  if (m_next != 0 || n_next == 1)
    rd.fail_here("coefficient n = " + std::to_string(n_next) + ", m = " + std::to_string(m_next) +
                 " before the terminator");
  main.degree = sv.degree = n_next - 1;
  return MagneticModel(std::move(name), {epoch}, {std::move(main)}, std::move(sv), epoch + 5.0);
}

MagneticModel MagneticModel::from_igrf_table(std::istream& in, std::string_view source_name) {
  LineReader rd(in, source_name);
  std::string first_comment;
  bool seen_comment = false;
  int degree_announced = 0;
  // Comment lines anywhere; the first names the generation, one may announce the degree.
  const auto next_data_line = [&]() {
    while (rd.next_nonblank()) {
      if (rd.tokens()[0].front() != '#') return true;
      if (!seen_comment) first_comment = rd.line(), seen_comment = true;
      if (degree_announced == 0) degree_announced = announced_degree(rd.line());
    }
    return false;
  };

  constexpr std::string_view header = "the header 'g/h n m <epochs...> <YYYY-YY>'";
  if (!next_data_line()) rd.fail_at_end(header);
  if (rd.tokens()[0] == "c/s" && !next_data_line()) rd.fail_at_end(header);
  const auto& t = rd.tokens();
  if (t.size() < 5 || t[0] != "g/h" || t[1] != "n" || t[2] != "m") rd.fail_here(header);
  std::vector<double> epochs;
  for (std::size_t i = 3; i + 1 < t.size(); ++i) {
    epochs.push_back(rd.number(t[i], "an epoch year"));
    if (epochs.size() > 1 && !(epochs.back() > epochs[epochs.size() - 2]))
      rd.fail("epochs in ascending order", quoted(t[i]));
  }
  const std::string_view span = t.back();
  const std::size_t dash = span.find('-');
  constexpr std::string_view span_text = "the secular-variation span 'YYYY-YY' (e.g. 2025-30)";
  if (dash == std::string_view::npos) rd.fail(span_text, quoted(span));
  const int sv_from = rd.integer(span.substr(0, dash), span_text);
  const int sv_to_digits = rd.integer(span.substr(dash + 1), span_text);
  int sv_to = sv_to_digits >= 100 ? sv_to_digits : sv_from - sv_from % 100 + sv_to_digits;
  if (sv_to <= sv_from && sv_to_digits < 100) sv_to += 100;
  if (sv_from != epochs.back() || sv_to <= sv_from)
    rd.fail(std::string(span_text) + " starting at the last epoch", quoted(span));
  const std::size_t columns = 3 + epochs.size() + 1;

  std::vector<GaussCoefficients> main(epochs.size(), sized(0));
  GaussCoefficients sv = sized(0);
  char kind_next = 'g';
  int n_next = 1, m_next = 0, degree = 0;
  while (next_data_line()) {
    const auto& row = rd.tokens();
    if (row.size() != columns)
      rd.fail_here(std::to_string(columns) + " fields 'g/h n m' and " +
                   std::to_string(epochs.size() + 1) + " values");
    const int n = rd.integer(row[1], "degree n"), m = rd.integer(row[2], "order m");
    if (row[0] != std::string_view(&kind_next, 1) || n != n_next || m != m_next)
      rd.fail_here(order_text(kind_next, n_next, m_next) + " (coefficients in order)");
    if (m == 0) {  // a new degree: the packed layout grows at the end
      degree = n;
      for (auto& c : main) grow(c, n);
      grow(sv, n);
    }
    const std::size_t k = GaussCoefficients::index(n, m);
    for (std::size_t e = 0; e < epochs.size(); ++e)
      (kind_next == 'g' ? main[e].g : main[e].h)[k] = rd.number(row[3 + e], "a coefficient");
    (kind_next == 'g' ? sv.g : sv.h)[k] = rd.number(row.back(), "a secular variation");

    if (kind_next == 'g' && m > 0)
      kind_next = 'h';
    else if (m < n)
      kind_next = 'g', ++m_next;
    else
      kind_next = 'g', ++n_next, m_next = 0;
  }
  if (degree == 0 || m_next != 0 || kind_next != 'g')
    rd.fail_at_end(order_text(kind_next, n_next, m_next));
  if (degree_announced != 0 && degree != degree_announced)
    rd.fail_at_end(order_text('g', n_next, 0) + " (the header announces degree " +
                   std::to_string(degree_announced) + ")");
  return MagneticModel(igrf_name(first_comment, source_name), std::move(epochs), std::move(main),
                       std::move(sv), sv_to);
}

}  // namespace plans::geomag
