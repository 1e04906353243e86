// Reading gpsd's regression files (test/daemon/X.log.chk): one line per echoed NMEA sentence and
// one JSON object per report. Only what the golden-log test needs: a report's class and the raw
// text of each top-level value, so that a number's printed precision is known.
#pragma once

#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace plans::nmea::testing {

struct Report {
  std::string cls;                           // "TPV", "SKY", "GST", ...
  std::map<std::string, std::string> value;  // top-level key → value text as printed ("20.62", "\"2027-...Z\"")

  bool has(const std::string& key) const { return value.contains(key); }
  // A numeric value and half a unit in its last printed digit.
  std::optional<double> number(const std::string& key) const {
    const auto it = value.find(key);
    if (it == value.end()) return std::nullopt;
    return std::strtod(it->second.c_str(), nullptr);
  }
  double half_ulp(const std::string& key) const {
    const std::string& t = value.at(key);
    const auto point = t.find('.');
    const int decimals = point == std::string::npos ? 0 : static_cast<int>(t.size() - point - 1);
    return 0.5 * std::pow(10.0, -decimals);
  }
  std::string text(const std::string& key) const {  // a string value without its quotes
    const std::string& t = value.at(key);
    return t.size() >= 2 && t.front() == '"' ? t.substr(1, t.size() - 2) : t;
  }
};

// The top-level members of one flat-ish JSON object (nested arrays/objects are skipped whole).
// nullopt if the line is not an object.
inline std::optional<Report> parse_report(std::string_view line) {
  if (line.empty() || line.front() != '{') return std::nullopt;
  Report r;
  std::size_t i = 1;
  const auto skip_string = [&line](std::size_t j) {  // j at the opening quote; returns past the closing one
    for (++j; j < line.size() && line[j] != '"'; ++j) {
      if (line[j] == '\\') ++j;
    }
    return j + 1;
  };
  while (i < line.size() && line[i] != '}') {
    if (line[i] == ',' || line[i] == ' ') {
      ++i;
      continue;
    }
    if (line[i] != '"') return std::nullopt;
    const std::size_t key_end = skip_string(i);
    const std::string key(line.substr(i + 1, key_end - i - 2));
    if (key_end >= line.size() || line[key_end] != ':') return std::nullopt;
    std::size_t j = key_end + 1;
    const std::size_t value_begin = j;
    int depth = 0;
    while (j < line.size()) {
      const char c = line[j];
      if (c == '"') {
        j = skip_string(j);
        continue;
      }
      if (c == '[' || c == '{') ++depth;
      if (c == ']' || c == '}') {
        if (depth == 0) break;
        --depth;
      }
      if (c == ',' && depth == 0) break;
      ++j;
    }
    r.value[key] = std::string(line.substr(value_begin, j - value_begin));
    i = j;
  }
  if (r.has("class")) r.cls = r.text("class");
  return r;
}

}  // namespace plans::nmea::testing
